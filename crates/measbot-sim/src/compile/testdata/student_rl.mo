package Lab
  model RL "R and L in series, written as equations"
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Modelica.Units.SI.Resistance R = 1.15;
    parameter Modelica.Units.SI.Inductance L = 3.39e-3;
  equation
    v = R*i + L*der(i);
  end RL;
  model Circuit
    Modelica.Electrical.Analog.Sources.StepVoltage source(V = 2, startTime = 0.001);
    RL branch;
    Modelica.Electrical.Analog.Basic.Ground ground;
  equation
    connect(source.p, branch.p);
    connect(branch.n, source.n);
    connect(source.n, ground.p);
    annotation(experiment(StopTime = 0.03, Interval = 1e-4));
  end Circuit;
end Lab;
