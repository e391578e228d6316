within Measbot.Library.Electrical;
model HeatedResistor "Linear resistor whose resistance depends on temperature"
  import SI = Modelica.Units.SI;
  parameter SI.Resistance R(start=1)
    "Resistance at the reference temperature";
  parameter SI.Temperature T_ref=300.15 "Reference temperature";
  parameter SI.LinearTemperatureCoefficient alpha=0
    "Temperature coefficient (R_actual = R*(1 + alpha*(T_heatPort - T_ref)))";
  parameter Boolean useHeatPort=false "Conditional heat port"
    annotation(Evaluate=true, HideResult=true, choices(checkBox=true), Dialog(tab="Advanced"));
  extends Modelica.Electrical.Analog.Interfaces.OnePort;
  extends Modelica.Electrical.Analog.Interfaces.ConditionalHeatPort(
    T=T_ref, final useHeatPort=useHeatPort);
  SI.Resistance R_actual
    "Actual resistance";
  Modelica.Blocks.Interfaces.RealOutput power(final quantity="Power", final unit="W")
    annotation (Placement(transformation(extent={{100,-70},{120,-50}}), iconTransformation(
          origin={0,-110}, extent={{-10,-10},{10,10}}, rotation=270)));
  Modelica.Thermal.HeatTransfer.Interfaces.HeatPort_a port(T(start=T_ref)=T_heatPort, Q_flow=-LossPower);
protected
  constant Real eps = 1e-15;
equation
  assert((1 + alpha*(T_heatPort - T_ref)) >= Modelica.Constants.eps,
    "Temperature outside scope of model!");
  R_actual = R*(1 + alpha*(T_heatPort - T_ref));
  v = R_actual*i;
  LossPower = v*i;
  power = LossPower;
  annotation (
    Documentation(info="<html>
<p>The resistance is <em>R_actual = R*(1 + alpha*(T - T_ref))</em>;
it may be \"negative\".</p>
</html>", revisions="<html><ul><li>2024: written for the measbot tests</li></ul></html>"),
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,
            100}}), graphics={
        Rectangle(
          extent={{-70,30},{70,-30}},
          lineColor={0,0,255},
          fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-90,0},{-70,0}}, color={0,0,255}),
        Text(
          extent={{-150,90},{150,50}},
          textString="%name",
          textColor={0,0,255}),
        Line(
          visible=useHeatPort,
          points={{0,-100},{0,-30}},
          color={127,0,0},
          pattern=LinePattern.Dot)}));
end HeatedResistor;
