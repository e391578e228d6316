model MotorStep
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.63)  annotation(
    Placement(visible = true, transformation(origin = {-30, 40}, extent = {{-10, -10}, {10, 10}}, rotation = 0)));
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 4.6e-3, i(start = 0, fixed = true))  annotation(
    Placement(visible = true, transformation(origin = {10, 40}, extent = {{-10, -10}, {10, 10}}, rotation = 0)));
  Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = 0.0533)  annotation(
    Placement(visible = true, transformation(origin = {40, 10}, extent = {{-10, -10}, {10, 10}}, rotation = 0)));
  Modelica.Electrical.Analog.Basic.Ground ground annotation(
    Placement(visible = true, transformation(origin = {-60, -30}, extent = {{-10, -10}, {10, 10}}, rotation = 0)));
  Modelica.Electrical.Analog.Sources.StepVoltage stepVoltage(V = 10, startTime = 0.1)  annotation(
    Placement(visible = true, transformation(origin = {-60, 10}, extent = {{-10, -10}, {10, 10}}, rotation = -90)));
  Modelica.Mechanics.Rotational.Components.Inertia inertia(J = 2.5e-5, phi(start = 0, fixed = true), w(start = 0, fixed = true))  annotation(
    Placement(visible = true, transformation(origin = {80, 10}, extent = {{-10, -10}, {10, 10}}, rotation = 0)));
equation
  connect(stepVoltage.p, resistor.p) annotation(
    Line(points = {{-60, 20}, {-60, 40}, {-40, 40}}, color = {0, 0, 255}));
  connect(resistor.n, inductor.p) annotation(
    Line(points = {{-20, 40}, {0, 40}}, color = {0, 0, 255}));
  connect(inductor.n, emf.p) annotation(
    Line(points = {{20, 40}, {40, 40}, {40, 20}}, color = {0, 0, 255}));
  connect(emf.n, ground.p) annotation(
    Line(points = {{40, 0}, {40, -20}, {-60, -20}}, color = {0, 0, 255}));
  connect(stepVoltage.n, ground.p) annotation(
    Line(points = {{-60, 0}, {-60, -20}}, color = {0, 0, 255}));
  connect(emf.flange, inertia.flange_a) annotation(
    Line(points = {{50, 10}, {70, 10}}));
  annotation(
    uses(Modelica(version = "4.0.0")),
    experiment(StartTime = 0, StopTime = 10, Tolerance = 1e-06, Interval = 0.001),
    __OpenModelica_simulationFlags(lv = "LOG_STATS", s = "dassl"),
    Diagram(coordinateSystem(extent = {{-100, -100}, {100, 100}})));
end MotorStep;
