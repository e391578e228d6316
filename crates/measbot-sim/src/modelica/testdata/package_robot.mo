within;
// A package written by hand, with comments in odd places.
package Robot "Measurement robot, hand-written"
  import SI = Modelica.Units.SI;
  import Modelica.Constants.pi;
  import Modelica.Mechanics.Rotational.*;
  import Modelica.Electrical.Analog.{Basic, Sources};

  /* The motor as a subsystem: electrical part, EMF and rotor inertia. */
  model Motor "DC motor M 586 0585"
    parameter SI.Resistance Rhalf = 0.815 "Half the armature resistance";
    parameter SI.Resistance R = 2*Rhalf "Armature resistance";
    parameter SI.Inductance L = 4.6e-3; // armature inductance
    parameter Real k(unit = "N.m/A") = 0.0533 "Torque constant";
    parameter SI.Inertia J = 2.5e-5 /* rotor */ "Rotor inertia";
    Modelica.Electrical.Analog.Interfaces.PositivePin p "Positive pin";
    Modelica.Electrical.Analog.Interfaces.NegativePin n;
    Modelica.Mechanics.Rotational.Interfaces.Flange_b flange "Shaft";
  protected
    Basic.Resistor resistor(final R = R);
    Basic.Inductor inductor(L = L);
    Basic.RotationalEMF emf(k = k);
    Modelica.Mechanics.Rotational.Components.Inertia rotor(J = J);
  equation
    connect(p, resistor.p);
    connect(resistor.n, inductor.p);
    connect(inductor.n,
            emf.p);
    connect(emf.n, n);
    connect(emf.flange, rotor.flange_a);
    connect(rotor.flange_b, flange);
  end Motor;

  model System "Motor on a voltage step, driving a load"
    parameter Real gain = 1;
    parameter Real Vstep = 10*gain "Step height";
    Motor motor(Rhalf = 0.8, L = 5e-3) annotation(Placement(transformation(extent = {{-10, -10}, {10, 10}})));
    Sources.StepVoltage source(V = Vstep, startTime = .5);
    Modelica.Electrical.Analog.Basic.Ground ground;
    Components.Inertia load(J = 1E-3, w(start = 0, fixed = true));
    Real angleDegrees = load.phi*180/pi;
  equation
    connect(source.p, motor.p);
    connect(source.n, motor.n);
    connect(source.n, ground.p);
    connect(motor.flange, load.flange_a);
    annotation(experiment(StopTime = 2, Interval = 1e-3));
  end System;
  annotation(uses(Modelica(version = "4.0.0")));
end Robot;
