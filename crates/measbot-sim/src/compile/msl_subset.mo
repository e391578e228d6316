// The part of the Modelica Standard Library 4.0.0 that measbot's equation compiler carries:
// the units, constants, interfaces and partial classes students extend, and the components of
// the lab's robot. Names, parameters (with their defaults and start values), connectors and
// equations are MSL 4.0.0's; graphics, documentation and the thermal ports' internals are left
// out. A class students use that is not here is refused by name.
package Modelica "Modelica Standard Library 4.0.0 (the subset measbot compiles)"
  package Units
    package SI
      type Time = Real(final quantity = "Time", final unit = "s");
      type Frequency = Real(final quantity = "Frequency", final unit = "Hz");
      type Angle = Real(final quantity = "Angle", final unit = "rad", displayUnit = "deg");
      type Length = Real(final quantity = "Length", final unit = "m");
      type Position = Length;
      type Distance = Length(min = 0);
      type Velocity = Real(final quantity = "Velocity", final unit = "m/s");
      type Acceleration = Real(final quantity = "Acceleration", final unit = "m/s2");
      type AngularVelocity = Real(final quantity = "AngularVelocity", final unit = "rad/s");
      type AngularAcceleration = Real(final quantity = "AngularAcceleration", final unit = "rad/s2");
      type AngularFrequency = Real(final quantity = "AngularFrequency", final unit = "rad/s");
      type Mass = Real(quantity = "Mass", final unit = "kg", min = 0);
      type MomentOfInertia = Real(final quantity = "MomentOfInertia", final unit = "kg.m2");
      type Inertia = MomentOfInertia;
      type Force = Real(final quantity = "Force", final unit = "N");
      type Torque = Real(final quantity = "Torque", final unit = "N.m");
      type TranslationalSpringConstant = Real(final quantity = "TranslationalSpringConstant", final unit = "N/m");
      type TranslationalDampingConstant = Real(final quantity = "TranslationalDampingConstant", final unit = "N.s/m");
      type RotationalSpringConstant = Real(final quantity = "RotationalSpringConstant", final unit = "N.m/rad");
      type RotationalDampingConstant = Real(final quantity = "RotationalDampingConstant", final unit = "N.m.s/rad");
      type Power = Real(final quantity = "Power", final unit = "W");
      type Energy = Real(final quantity = "Energy", final unit = "J");
      type ThermodynamicTemperature = Real(final quantity = "ThermodynamicTemperature", final unit = "K", min = 0.0, start = 288.15, nominal = 300, displayUnit = "degC");
      type Temperature = ThermodynamicTemperature;
      type TemperatureDifference = Real(final quantity = "ThermodynamicTemperature", final unit = "K");
      type HeatFlowRate = Real(final quantity = "Power", final unit = "W");
      type LinearTemperatureCoefficient = Real(final quantity = "LinearTemperatureCoefficient", final unit = "1/K");
      type ElectricCurrent = Real(final quantity = "ElectricCurrent", final unit = "A");
      type Current = ElectricCurrent;
      type ElectricCharge = Real(final quantity = "ElectricCharge", final unit = "C");
      type ElectricPotential = Real(final quantity = "ElectricPotential", final unit = "V");
      type Voltage = ElectricPotential;
      type Resistance = Real(final quantity = "Resistance", final unit = "Ohm");
      type Conductance = Real(final quantity = "Conductance", final unit = "S");
      type Capacitance = Real(final quantity = "Capacitance", final unit = "F", min = 0);
      type Inductance = Real(final quantity = "Inductance", final unit = "H");
      type MagneticFlux = Real(final quantity = "MagneticFlux", final unit = "Wb");
      type ElectricalTorqueConstant = Real(final quantity = "ElectricalTorqueConstant", final unit = "N.m/A");
      type Area = Real(final quantity = "Area", final unit = "m2");
      type Volume = Real(final quantity = "Volume", final unit = "m3");
      type Density = Real(final quantity = "Density", final unit = "kg/m3", displayUnit = "g/cm3", min = 0.0);
      type Pressure = Real(final quantity = "Pressure", final unit = "Pa", displayUnit = "bar");
      type Efficiency = Real(final quantity = "Efficiency", final unit = "1", min = 0);
      type Radius = Length(min = 0);
      type Diameter = Length(min = 0);
      type Height = Length(min = 0);
      type AngularMomentum = Real(final quantity = "AngularMomentum", final unit = "kg.m2/s");
      type Momentum = Real(final quantity = "Momentum", final unit = "kg.m/s");
      type Work = Real(final quantity = "Work", final unit = "J");
      type Period = Real(final quantity = "Time", final unit = "s");
      type Duration = Time;
      type DimensionlessRatio = Real(final quantity = "DimensionlessRatio", final unit = "1");
      type Reluctance = Real(final quantity = "Reluctance", final unit = "H-1");
      type Permeability = Real(final quantity = "Permeability", final unit = "V.s/(A.m)");
      type MagneticFluxDensity = Real(final quantity = "MagneticFluxDensity", final unit = "T");
      type ElectricalForceConstant = Real(final quantity = "ElectricalForceConstant", final unit = "N/A");
      type ThermalConductance = Real(final quantity = "ThermalConductance", final unit = "W/K");
      type HeatCapacity = Real(final quantity = "HeatCapacity", final unit = "J/K");
    end SI;
  end Units;
  package Constants
    final constant Real pi = 2*Modelica.Math.asin(1.0);
    final constant Real e = Modelica.Math.exp(1.0);
    final constant Real eps = 2.220446049250313e-16 "Biggest number such that 1.0 + eps = 1.0";
    final constant Real small = 1.0e-60 "Smallest number such that small and -small are representable";
    final constant Real inf = 1.0e60 "Biggest Real number such that inf and -inf are representable";
    final constant Modelica.Units.SI.Acceleration g_n = 9.80665 "Standard acceleration of gravity on earth";
  end Constants;
  package Thermal
    import Modelica.Units.SI;
    package HeatTransfer
      package Interfaces
        connector HeatPort_a
          Modelica.Units.SI.Temperature T "Port temperature";
          flow Modelica.Units.SI.HeatFlowRate Q_flow "Heat flow rate (positive if flowing from outside into the component)";
        end HeatPort_a;
        partial model PartialElementaryConditionalHeatPortWithoutT
          parameter Boolean useHeatPort = false "=true, if heatPort is enabled";
          HeatPort_a heatPort(final Q_flow = -lossPower) if useHeatPort "Optional port to which dissipated losses are transported in form of heat";
          Modelica.Units.SI.Power lossPower "Loss power leaving component via heatPort (> 0, if heat is flowing out of component)";
        end PartialElementaryConditionalHeatPortWithoutT;
      end Interfaces;
    end HeatTransfer;
  end Thermal;
  package Electrical
    import Modelica.Units.SI;
    package Analog
      package Interfaces
        connector Pin "Pin of an electrical component"
          Modelica.Units.SI.ElectricPotential v "Potential at the pin";
          flow Modelica.Units.SI.Current i "Current flowing into the pin";
        end Pin;
        connector PositivePin "Positive pin of an electrical component"
          Modelica.Units.SI.ElectricPotential v "Potential at the pin";
          flow Modelica.Units.SI.Current i "Current flowing into the pin";
        end PositivePin;
        connector NegativePin "Negative pin of an electrical component"
          Modelica.Units.SI.ElectricPotential v "Potential at the pin";
          flow Modelica.Units.SI.Current i "Current flowing into the pin";
        end NegativePin;
        partial model TwoPin "Component with two electrical pins"
          Modelica.Units.SI.Voltage v "Voltage drop of the two pins (= p.v - n.v)";
          PositivePin p "Positive electrical pin";
          NegativePin n "Negative electrical pin";
        equation
          v = p.v - n.v;
        end TwoPin;
        partial model OnePort "Component with two electrical pins p and n and current i from p to n"
          extends TwoPin;
          Modelica.Units.SI.Current i "Current flowing from pin p to pin n";
        equation
          0 = p.i + n.i;
          i = p.i;
        end OnePort;
        partial model FourPin "Component with two pairs of electrical pins"
          Modelica.Units.SI.Voltage v1 "Voltage drop of port 1 (= p1.v - n1.v)";
          Modelica.Units.SI.Voltage v2 "Voltage drop of port 2 (= p2.v - n2.v)";
          Modelica.Units.SI.Current i1 "Current flowing from pos. to neg. pin of port 1";
          Modelica.Units.SI.Current i2 "Current flowing from pos. to neg. pin of port 2";
          PositivePin p1 "Positive electrical pin of port 1";
          NegativePin n1 "Negative electrical pin of port 1";
          PositivePin p2 "Positive electrical pin of port 2";
          NegativePin n2 "Negative electrical pin of port 2";
        equation
          v1 = p1.v - n1.v;
          v2 = p2.v - n2.v;
          i1 = p1.i;
          i2 = p2.i;
        end FourPin;
        partial model TwoPort "Component with two electrical ports, including current"
          extends FourPin;
        equation
          0 = p1.i + n1.i;
          0 = p2.i + n2.i;
        end TwoPort;
        partial model ConditionalHeatPort "Partial model to include a conditional HeatPort in order to describe the power loss via a thermal network"
          parameter Boolean useHeatPort = false "=true, if heatPort is enabled";
          parameter Modelica.Units.SI.Temperature T = 293.15 "Fixed device temperature if useHeatPort = false";
          Modelica.Thermal.HeatTransfer.Interfaces.HeatPort_a heatPort(final T = T_heatPort, final Q_flow = -LossPower) if useHeatPort "Conditional heat port";
          Modelica.Units.SI.Power LossPower "Loss power leaving component via heatPort";
          Modelica.Units.SI.Temperature T_heatPort "Temperature of heatPort";
        equation
          if not useHeatPort then
            T_heatPort = T;
          end if;
        end ConditionalHeatPort;
      end Interfaces;
      package Basic
        model Ground "Ground node"
          Interfaces.Pin p;
        equation
          p.v = 0;
        end Ground;
        model Resistor "Ideal linear electrical resistor"
          parameter Modelica.Units.SI.Resistance R(start = 1) "Resistance at temperature T_ref";
          parameter Modelica.Units.SI.Temperature T_ref = 300.15 "Reference temperature";
          parameter Modelica.Units.SI.LinearTemperatureCoefficient alpha = 0 "Temperature coefficient of resistance (R_actual = R*(1 + alpha*(T_heatPort - T_ref))";
          extends Modelica.Electrical.Analog.Interfaces.OnePort;
          extends Modelica.Electrical.Analog.Interfaces.ConditionalHeatPort(T = T_ref);
          Modelica.Units.SI.Resistance R_actual "Actual resistance = R*(1 + alpha*(T_heatPort - T_ref))";
        equation
          assert((1 + alpha*(T_heatPort - T_ref)) >= Modelica.Constants.eps, "Temperature outside scope of model!");
          R_actual = R*(1 + alpha*(T_heatPort - T_ref));
          v = R_actual*i;
          LossPower = v*i;
        end Resistor;
        model Conductor "Ideal linear electrical conductor"
          parameter Modelica.Units.SI.Conductance G(start = 1) "Conductance at temperature T_ref";
          parameter Modelica.Units.SI.Temperature T_ref = 300.15 "Reference temperature";
          parameter Modelica.Units.SI.LinearTemperatureCoefficient alpha = 0 "Temperature coefficient of conductance (G_actual = G/(1 + alpha*(T_heatPort - T_ref))";
          extends Modelica.Electrical.Analog.Interfaces.OnePort;
          extends Modelica.Electrical.Analog.Interfaces.ConditionalHeatPort(T = T_ref);
          Modelica.Units.SI.Conductance G_actual "Actual conductance = G/(1 + alpha*(T_heatPort - T_ref))";
        equation
          assert((1 + alpha*(T_heatPort - T_ref)) >= Modelica.Constants.eps, "Temperature outside scope of model!");
          G_actual = G/(1 + alpha*(T_heatPort - T_ref));
          i = G_actual*v;
          LossPower = v*i;
        end Conductor;
        model Inductor "Ideal linear electrical inductor"
          extends Interfaces.OnePort(i(start = 0));
          parameter Modelica.Units.SI.Inductance L(start = 1) "Inductance";
        equation
          L*der(i) = v;
        end Inductor;
        model Capacitor "Ideal linear electrical capacitor"
          extends Interfaces.OnePort(v(start = 0));
          parameter Modelica.Units.SI.Capacitance C(start = 1) "Capacitance";
        equation
          i = C*der(v);
        end Capacitor;
        model RotationalEMF "Electromotoric force (electric/mechanic transformer)"
          parameter Boolean useSupport = false "= true, if support flange enabled, otherwise implicitly grounded";
          parameter Modelica.Units.SI.ElectricalTorqueConstant k(start = 1) "Transformation coefficient";
          Modelica.Units.SI.Voltage v "Voltage drop between the two pins";
          Modelica.Units.SI.Current i "Current flowing from positive to negative pin";
          Modelica.Units.SI.Angle phi "Angle of shaft flange with respect to support (= flange.phi - support.phi)";
          Modelica.Units.SI.AngularVelocity w "Angular velocity of flange relative to support";
          Modelica.Units.SI.Torque tau "Torque of flange";
          Modelica.Units.SI.Torque tauElectrical "Electrical torque";
          Interfaces.PositivePin p "Positive pin";
          Interfaces.NegativePin n "Negative pin";
          Modelica.Mechanics.Rotational.Interfaces.Flange_b flange "Flange";
          Modelica.Mechanics.Rotational.Interfaces.Support support if useSupport "Support/housing of emf shaft";
        protected
          Modelica.Mechanics.Rotational.Components.Fixed fixed if not useSupport;
          Modelica.Mechanics.Rotational.Interfaces.InternalSupport internalSupport(tau = -tau);
        equation
          v = p.v - n.v;
          0 = p.i + n.i;
          i = p.i;
          phi = flange.phi - internalSupport.phi;
          w = der(phi);
          k*w = v;
          tau = -k*i;
          tauElectrical = -tau;
          tau = flange.tau;
          connect(internalSupport.flange, support);
          connect(internalSupport.flange, fixed.flange);
        end RotationalEMF;
      end Basic;
      package Sources
        model SignalVoltage "Generic voltage source using the input signal as source voltage"
          Interfaces.PositivePin p "Positive electrical pin";
          Interfaces.NegativePin n "Negative electrical pin";
          Modelica.Blocks.Interfaces.RealInput v(unit = "V") "Voltage between pin p and n (= p.v - n.v) as input signal";
          Modelica.Units.SI.Current i "Current flowing from pin p to pin n";
        equation
          v = p.v - n.v;
          0 = p.i + n.i;
          i = p.i;
        end SignalVoltage;
        model SignalCurrent "Generic current source using the input signal as source current"
          Interfaces.PositivePin p "Positive electrical pin";
          Interfaces.NegativePin n "Negative electrical pin";
          Modelica.Blocks.Interfaces.RealInput i(unit = "A") "Current flowing from pin p to pin n as input signal";
          Modelica.Units.SI.Voltage v "Voltage drop between the two pins (= p.v - n.v)";
        equation
          v = p.v - n.v;
          0 = p.i + n.i;
          i = p.i;
        end SignalCurrent;
        model ConstantVoltage "Source for constant voltage"
          parameter Modelica.Units.SI.Voltage V(start = 1) "Value of constant voltage";
          extends Interfaces.OnePort;
        equation
          v = V;
        end ConstantVoltage;
        model ConstantCurrent "Source for constant current"
          parameter Modelica.Units.SI.Current I(start = 1) "Value of constant current";
          extends Interfaces.OnePort;
        equation
          i = I;
        end ConstantCurrent;
        model StepVoltage "Step voltage source (MSL's VoltageSource with a Step signal, written out)"
          parameter Modelica.Units.SI.Voltage V(start = 1) "Height of step";
          parameter Modelica.Units.SI.Voltage offset = 0 "Voltage offset";
          parameter Modelica.Units.SI.Time startTime = 0 "Time offset";
          extends Interfaces.OnePort;
        equation
          v = offset + (if time < startTime then 0 else V);
        end StepVoltage;
        model StepCurrent "Step current source (MSL's CurrentSource with a Step signal, written out)"
          parameter Modelica.Units.SI.Current I(start = 1) "Height of step";
          parameter Modelica.Units.SI.Current offset = 0 "Current offset";
          parameter Modelica.Units.SI.Time startTime = 0 "Time offset";
          extends Interfaces.OnePort;
        equation
          i = offset + (if time < startTime then 0 else I);
        end StepCurrent;
        model SineVoltage "Sine voltage source (MSL's VoltageSource with a Sine signal, written out)"
          parameter Modelica.Units.SI.Voltage V(start = 1) "Amplitude of sine wave";
          parameter Modelica.Units.SI.Angle phase = 0 "Phase of sine wave";
          parameter Modelica.Units.SI.Frequency f(start = 1) "Frequency of sine wave";
          parameter Modelica.Units.SI.Voltage offset = 0 "Voltage offset";
          parameter Modelica.Units.SI.Time startTime = 0 "Time offset";
          extends Interfaces.OnePort;
        equation
          v = offset + (if time < startTime then 0 else V*Modelica.Math.sin(2*Modelica.Constants.pi*f*(time - startTime) + phase));
        end SineVoltage;
        model SineCurrent "Sine current source (MSL's CurrentSource with a Sine signal, written out)"
          parameter Modelica.Units.SI.Current I(start = 1) "Amplitude of sine wave";
          parameter Modelica.Units.SI.Angle phase = 0 "Phase of sine wave";
          parameter Modelica.Units.SI.Frequency f(start = 1) "Frequency of sine wave";
          parameter Modelica.Units.SI.Current offset = 0 "Current offset";
          parameter Modelica.Units.SI.Time startTime = 0 "Time offset";
          extends Interfaces.OnePort;
        equation
          i = offset + (if time < startTime then 0 else I*Modelica.Math.sin(2*Modelica.Constants.pi*f*(time - startTime) + phase));
        end SineCurrent;
        model RampVoltage "Ramp voltage source (MSL's VoltageSource with a Ramp signal, written out)"
          parameter Modelica.Units.SI.Voltage V(start = 1) "Height of ramp";
          parameter Modelica.Units.SI.Time duration(min = 0.0, start = 2) "Duration of ramp";
          parameter Modelica.Units.SI.Voltage offset = 0 "Voltage offset";
          parameter Modelica.Units.SI.Time startTime = 0 "Time offset";
          extends Interfaces.OnePort;
        equation
          v = offset + (if time < startTime then 0 else if time < (startTime + duration) then (time - startTime)*V/duration else V);
        end RampVoltage;
      end Sources;
      package Sensors
        model CurrentSensor "Sensor to measure the current in a branch"
          Interfaces.PositivePin p "Positive electrical pin";
          Interfaces.NegativePin n "Negative electrical pin";
          Modelica.Blocks.Interfaces.RealOutput i(unit = "A") "Current in the branch from p to n as output signal";
        equation
          p.v = n.v;
          p.i = i;
          n.i = -i;
        end CurrentSensor;
        model VoltageSensor "Sensor to measure the voltage between two pins"
          Interfaces.PositivePin p "Positive electrical pin";
          Interfaces.NegativePin n "Negative electrical pin";
          Modelica.Blocks.Interfaces.RealOutput v(unit = "V") "Voltage between pin p and n (= p.v - n.v) as output signal";
        equation
          p.i = 0;
          n.i = 0;
          v = p.v - n.v;
        end VoltageSensor;
      end Sensors;
    end Analog;
  end Electrical;
  package Mechanics
    import Modelica.Units.SI;
    package Rotational
      package Interfaces
        connector Flange "One-dimensional rotational flange"
          Modelica.Units.SI.Angle phi "Absolute rotation angle of flange";
          flow Modelica.Units.SI.Torque tau "Cut torque in the flange";
        end Flange;
        connector Flange_a "One-dimensional rotational flange of a shaft (filled circle icon)"
          extends Flange;
        end Flange_a;
        connector Flange_b "One-dimensional rotational flange of a shaft (non-filled circle icon)"
          extends Flange;
        end Flange_b;
        connector Support "Support/housing flange of a one-dimensional rotational shaft"
          extends Flange;
        end Support;
        model InternalSupport "Adapter model to utilize conditional support connector"
          input Modelica.Units.SI.Torque tau "External support torque (must be computed via torque balance in model where InternalSupport is used; = flange.tau)";
          Modelica.Units.SI.Angle phi "External support angle (= flange.phi)";
          Flange_a flange "Internal support flange (must be connected to the conditional support connector for useSupport=true and to conditional fixed model for useSupport=false)";
        equation
          flange.tau = tau;
          flange.phi = phi;
        end InternalSupport;
        partial model PartialTwoFlanges "Partial model for a component with two rotational 1-dim. shaft flanges"
          Flange_a flange_a "Flange of left shaft";
          Flange_b flange_b "Flange of right shaft";
        end PartialTwoFlanges;
        partial model PartialCompliant "Partial model for the compliant connection of two rotational 1-dim. shaft flanges"
          Modelica.Units.SI.Angle phi_rel(start = 0) "Relative rotation angle (= flange_b.phi - flange_a.phi)";
          Modelica.Units.SI.Torque tau "Torque between flanges (= flange_b.tau)";
          Flange_a flange_a "Left flange of compliant 1-dim. rotational component";
          Flange_b flange_b "Right flange of compliant 1-dim. rotational component";
        equation
          phi_rel = flange_b.phi - flange_a.phi;
          flange_b.tau = tau;
          flange_a.tau = -tau;
        end PartialCompliant;
        partial model PartialCompliantWithRelativeStates "Partial model for the compliant connection of two rotational 1-dim. shaft flanges where the relative angle and speed are used as preferred states"
          Modelica.Units.SI.Angle phi_rel(start = 0, stateSelect = stateSelect, nominal = if phi_nominal >= Modelica.Constants.eps then phi_nominal else 1) "Relative rotation angle (= flange_b.phi - flange_a.phi)";
          Modelica.Units.SI.AngularVelocity w_rel(start = 0, stateSelect = stateSelect) "Relative angular velocity (= der(phi_rel))";
          Modelica.Units.SI.AngularAcceleration a_rel(start = 0) "Relative angular acceleration (= der(w_rel))";
          Modelica.Units.SI.Torque tau "Torque between flanges (= flange_b.tau)";
          Flange_a flange_a "Left flange of compliant 1-dim. rotational component";
          Flange_b flange_b "Right flange of compliant 1-dim. rotational component";
          parameter Modelica.Units.SI.Angle phi_nominal(displayUnit = "rad", min = 0.0) = 1e-4 "Nominal value of phi_rel (used for scaling)";
          parameter StateSelect stateSelect = StateSelect.prefer "Priority to use phi_rel and w_rel as states";
        equation
          phi_rel = flange_b.phi - flange_a.phi;
          w_rel = der(phi_rel);
          a_rel = der(w_rel);
          flange_b.tau = tau;
          flange_a.tau = -tau;
        end PartialCompliantWithRelativeStates;
        partial model PartialElementaryOneFlangeAndSupport2 "Partial model for a component with one rotational 1-dim. shaft flange and a support used for textual modeling, i.e., for elementary models"
          parameter Boolean useSupport = false "= true, if support flange enabled, otherwise implicitly grounded";
          Flange_b flange "Flange of shaft";
          Support support(phi = phi_support, tau = -flange.tau) if useSupport "Support/housing of component";
        protected
          Modelica.Units.SI.Angle phi_support "Absolute angle of support flange";
        equation
          if not useSupport then
            phi_support = 0;
          end if;
        end PartialElementaryOneFlangeAndSupport2;
        partial model PartialElementaryTwoFlangesAndSupport2 "Partial model for a component with two rotational 1-dim. shaft flanges and a support used for textual modeling, i.e., for elementary models"
          parameter Boolean useSupport = false "= true, if support flange enabled, otherwise implicitly grounded";
          Flange_a flange_a "Flange of left shaft";
          Flange_b flange_b "Flange of right shaft";
          Support support(phi = phi_support, tau = -flange_a.tau - flange_b.tau) if useSupport "Support/housing of component";
        protected
          Modelica.Units.SI.Angle phi_support "Absolute angle of support flange";
        equation
          if not useSupport then
            phi_support = 0;
          end if;
        end PartialElementaryTwoFlangesAndSupport2;
        partial model PartialTorque "Partial model of a torque acting at the flange (accelerates the flange)"
          extends Modelica.Mechanics.Rotational.Interfaces.PartialElementaryOneFlangeAndSupport2;
          Modelica.Units.SI.Angle phi "Angle of flange with respect to support (= flange.phi - support.phi)";
        equation
          phi = flange.phi - phi_support;
        end PartialTorque;
        partial model PartialAbsoluteSensor "Partial model to measure a single absolute flange variable"
          Flange_a flange "Flange of shaft from which sensor information shall be measured";
        equation
          0 = flange.tau;
        end PartialAbsoluteSensor;
        partial model PartialRelativeSensor "Partial model to measure a single relative variable between two flanges"
          Flange_a flange_a "Left flange of shaft";
          Flange_b flange_b "Right flange of shaft";
        equation
          0 = flange_a.tau + flange_b.tau;
        end PartialRelativeSensor;
        partial model PartialElementaryRotationalToTranslational "Partial model to transform rotational into translational motion"
          parameter Boolean useSupportR = false "= true, if rotational support flange enabled, otherwise implicitly grounded";
          parameter Boolean useSupportT = false "= true, if translational support flange enabled, otherwise implicitly grounded";
          Flange_a flangeR "Flange of rotational shaft";
          Modelica.Mechanics.Translational.Interfaces.Flange_b flangeT "Flange of translational rod";
          Support supportR if useSupportR "Rotational support/housing of component";
          Modelica.Mechanics.Translational.Interfaces.Support supportT if useSupportT "Translational support/housing of component";
        protected
          InternalSupport internalSupportR(tau = -flangeR.tau);
          Modelica.Mechanics.Translational.Interfaces.InternalSupport internalSupportT(f = -flangeT.f);
          Modelica.Mechanics.Rotational.Components.Fixed fixedR if not useSupportR;
          Modelica.Mechanics.Translational.Components.Fixed fixedT if not useSupportT;
        equation
          connect(internalSupportR.flange, supportR);
          connect(internalSupportR.flange, fixedR.flange);
          connect(fixedT.flange, internalSupportT.flange);
          connect(internalSupportT.flange, supportT);
        end PartialElementaryRotationalToTranslational;
      end Interfaces;
      package Components
        model Fixed "Flange fixed in housing at a given angle"
          parameter Modelica.Units.SI.Angle phi0 = 0 "Fixed offset angle of housing";
          Interfaces.Flange_b flange "(right) flange fixed in housing";
        equation
          flange.phi = phi0;
        end Fixed;
        model Inertia "1D-rotational component with inertia"
          extends Rotational.Interfaces.PartialTwoFlanges;
          parameter Modelica.Units.SI.Inertia J(min = 0, start = 1) "Moment of inertia";
          parameter StateSelect stateSelect = StateSelect.default "Priority to use phi and w as states";
          Modelica.Units.SI.Angle phi(stateSelect = stateSelect) "Absolute rotation angle of component";
          Modelica.Units.SI.AngularVelocity w(stateSelect = stateSelect) "Absolute angular velocity of component (= der(phi))";
          Modelica.Units.SI.AngularAcceleration a "Absolute angular acceleration of component (= der(w))";
        equation
          phi = flange_a.phi;
          phi = flange_b.phi;
          w = der(phi);
          a = der(w);
          J*a = flange_a.tau + flange_b.tau;
        end Inertia;
        model Spring "Linear 1D rotational spring"
          extends Modelica.Mechanics.Rotational.Interfaces.PartialCompliant;
          parameter Modelica.Units.SI.RotationalSpringConstant c(final min = 0, start = 1.0e5) "Spring constant";
          parameter Modelica.Units.SI.Angle phi_rel0 = 0 "Unstretched spring angle";
        equation
          tau = c*(phi_rel - phi_rel0);
        end Spring;
        model Damper "Linear 1D rotational damper"
          extends Modelica.Mechanics.Rotational.Interfaces.PartialCompliantWithRelativeStates;
          parameter Modelica.Units.SI.RotationalDampingConstant d(final min = 0, start = 0) "Damping constant";
          extends Modelica.Thermal.HeatTransfer.Interfaces.PartialElementaryConditionalHeatPortWithoutT;
        equation
          tau = d*w_rel;
          lossPower = tau*w_rel;
        end Damper;
        model SpringDamper "Linear 1D rotational spring and damper in parallel"
          parameter Modelica.Units.SI.RotationalSpringConstant c(final min = 0, start = 1.0e5) "Spring constant";
          parameter Modelica.Units.SI.RotationalDampingConstant d(final min = 0, start = 0) "Damping constant";
          parameter Modelica.Units.SI.Angle phi_rel0 = 0 "Unstretched spring angle";
          extends Modelica.Mechanics.Rotational.Interfaces.PartialCompliantWithRelativeStates;
          extends Modelica.Thermal.HeatTransfer.Interfaces.PartialElementaryConditionalHeatPortWithoutT;
        protected
          Modelica.Units.SI.Torque tau_c "Spring torque";
          Modelica.Units.SI.Torque tau_d "Damping torque";
        equation
          tau_c = c*(phi_rel - phi_rel0);
          tau_d = d*w_rel;
          tau = tau_c + tau_d;
          lossPower = tau_d*w_rel;
        end SpringDamper;
        model IdealGear "Ideal gear without inertia"
          extends Modelica.Mechanics.Rotational.Interfaces.PartialElementaryTwoFlangesAndSupport2;
          parameter Real ratio(start = 1) "Transmission ratio (flange_a.phi/flange_b.phi)";
          Modelica.Units.SI.Angle phi_a "Angle between left shaft flange and support";
          Modelica.Units.SI.Angle phi_b "Angle between right shaft flange and support";
        equation
          phi_a = flange_a.phi - phi_support;
          phi_b = flange_b.phi - phi_support;
          phi_a = ratio*phi_b;
          0 = ratio*flange_a.tau + flange_b.tau;
        end IdealGear;
        model IdealGearR2T "Gearbox transforming rotational into translational motion"
          extends Rotational.Interfaces.PartialElementaryRotationalToTranslational;
          parameter Real ratio(final unit = "rad/m", start = 1) "Transmission ratio (flange_a.phi/flange_b.s)";
        equation
          (flangeR.phi - internalSupportR.phi) = ratio*(flangeT.s - internalSupportT.s);
          0 = ratio*flangeR.tau + flangeT.f;
        end IdealGearR2T;
        model ElastoBacklash "Backlash connected in series to linear spring and damper (backlash is modeled with elasticity)"
          parameter Modelica.Units.SI.RotationalSpringConstant c(final min = Modelica.Constants.small, start = 1.0e5) "Spring constant (c > 0 required)";
          parameter Modelica.Units.SI.RotationalDampingConstant d(final min = 0, start = 0) "Damping constant";
          parameter Modelica.Units.SI.Angle b(final min = 0) = 0 "Total backlash";
          parameter Modelica.Units.SI.Angle phi_rel0 = 0 "Unstretched spring angle";
          extends Modelica.Mechanics.Rotational.Interfaces.PartialCompliantWithRelativeStates;
          extends Modelica.Thermal.HeatTransfer.Interfaces.PartialElementaryConditionalHeatPortWithoutT;
        protected
          final parameter Modelica.Units.SI.Angle bMax = b/2 "Backlash in range bMin <= phi_rel - phi_rel0 <= bMax";
          final parameter Modelica.Units.SI.Angle bMin = -bMax "Backlash in range bMin <= phi_rel - phi_rel0 <= bMax";
          Modelica.Units.SI.Torque tau_c;
          Modelica.Units.SI.Torque tau_d;
          Modelica.Units.SI.Angle phi_diff = phi_rel - phi_rel0;
          constant Modelica.Units.SI.Angle bEps = 1e-10 "Minimum backlash";
        equation
          if initial() then
            tau_c = if phi_diff > 1.5*bMax then c*(phi_diff - bMax) else if phi_diff < 1.5*bMin then c*(phi_diff - bMin) else (c/3)*phi_diff;
            tau_d = d*w_rel;
            tau = tau_c + tau_d;
            lossPower = tau_d*w_rel;
          else
            tau_c = if abs(b) <= bEps then c*phi_diff else if phi_diff > bMax then c*(phi_diff - bMax) else if phi_diff < bMin then c*(phi_diff - bMin) else 0;
            tau_d = d*w_rel;
            tau = if abs(b) <= bEps then tau_c + tau_d else if phi_diff > bMax then smooth(0, noEvent(if tau_c + tau_d <= 0 then 0 else tau_c + min(tau_c, tau_d))) else if phi_diff < bMin then smooth(0, noEvent(if tau_c + tau_d >= 0 then 0 else tau_c + max(tau_c, tau_d))) else 0;
            lossPower = if abs(b) <= bEps then tau_d*w_rel else if phi_diff > bMax then smooth(0, noEvent(if tau_c + tau_d <= 0 then 0 else min(tau_c, tau_d)*w_rel)) else if phi_diff < bMin then smooth(0, noEvent(if tau_c + tau_d >= 0 then 0 else max(tau_c, tau_d)*w_rel)) else 0;
          end if;
        end ElastoBacklash;
      end Components;
      package Sources
        model Torque "Input signal acting as external torque on a flange"
          extends Modelica.Mechanics.Rotational.Interfaces.PartialElementaryOneFlangeAndSupport2;
          Modelica.Blocks.Interfaces.RealInput tau(unit = "N.m") "Accelerating torque acting at flange (= -flange.tau)";
        equation
          flange.tau = -tau;
        end Torque;
        model ConstantTorque "Constant torque, not dependent on speed"
          extends Rotational.Interfaces.PartialTorque;
          parameter Modelica.Units.SI.Torque tau_constant "Constant torque (if negative, torque is acting as load in positive direction of rotation)";
          Modelica.Units.SI.AngularVelocity w "Angular velocity of flange with respect to support (= der(phi))";
          Modelica.Units.SI.Torque tau "Accelerating torque acting at flange (= -flange.tau)";
        equation
          w = der(phi);
          tau = -flange.tau;
          tau = tau_constant;
        end ConstantTorque;
      end Sources;
      package Sensors
        model AngleSensor "Ideal sensor to measure the absolute flange angle"
          extends Modelica.Mechanics.Rotational.Interfaces.PartialAbsoluteSensor;
          Modelica.Blocks.Interfaces.RealOutput phi(unit = "rad", displayUnit = "deg") "Absolute angle of flange as output signal";
        equation
          phi = flange.phi;
        end AngleSensor;
        model SpeedSensor "Ideal sensor to measure the absolute flange angular velocity"
          extends Rotational.Interfaces.PartialAbsoluteSensor;
          Modelica.Blocks.Interfaces.RealOutput w(unit = "rad/s") "Absolute angular velocity of flange as output signal";
        equation
          w = der(flange.phi);
        end SpeedSensor;
        model TorqueSensor "Ideal sensor to measure the torque between two flanges (= flange_a.tau)"
          extends Rotational.Interfaces.PartialRelativeSensor;
          Modelica.Blocks.Interfaces.RealOutput tau(unit = "N.m") "Torque in flange flange_a and flange_b (tau = flange_a.tau = -flange_b.tau) as output signal";
        equation
          flange_a.phi = flange_b.phi;
          flange_a.tau = tau;
        end TorqueSensor;
      end Sensors;
    end Rotational;
    package Translational
      package Interfaces
        connector Flange "One-dimensional translational flange"
          Modelica.Units.SI.Position s "Absolute position of flange";
          flow Modelica.Units.SI.Force f "Cut force directed into flange";
        end Flange;
        connector Flange_a "(left) 1D translational flange (flange axis directed INTO cut plane, e. g. from left to right)"
          extends Flange;
        end Flange_a;
        connector Flange_b "(right) 1D translational flange (flange axis directed OUT OF cut plane)"
          extends Flange;
        end Flange_b;
        connector Support "Support/housing 1D translational flange"
          extends Flange;
        end Support;
        model InternalSupport "Adapter model to utilize conditional support connector"
          input Modelica.Units.SI.Force f "External support force (must be computed via force balance in model where InternalSupport is used; = flange.f)";
          Modelica.Units.SI.Position s "External support position (= flange.s)";
          Flange_a flange "Internal support flange (must be connected to the conditional support connector for useSupport=true and to conditional fixed model for useSupport=false)";
        equation
          flange.f = f;
          flange.s = s;
        end InternalSupport;
        partial model PartialTwoFlanges "Component with two translational 1D flanges"
          Flange_a flange_a "(left) driving flange (flange axis directed into cut plane, e. g. from left to right)";
          Flange_b flange_b "(right) driven flange (flange axis directed out of cut plane)";
        end PartialTwoFlanges;
        partial model PartialRigid "Rigid connection of two translational 1D flanges"
          Modelica.Units.SI.Position s "Absolute position of center of component (s = flange_a.s + L/2 = flange_b.s - L/2)";
          parameter Modelica.Units.SI.Length L(start = 0) "Length of component, from left flange to right flange (= flange_b.s - flange_a.s)";
          extends Translational.Interfaces.PartialTwoFlanges;
        equation
          flange_a.s = s - L/2;
          flange_b.s = s + L/2;
        end PartialRigid;
        partial model PartialCompliant "Compliant connection of two translational 1D flanges"
          extends Translational.Interfaces.PartialTwoFlanges;
          Modelica.Units.SI.Position s_rel(start = 0) "Relative distance (= flange_b.s - flange_a.s)";
          Modelica.Units.SI.Force f "Force between flanges (positive in direction of flange axis R)";
        equation
          s_rel = flange_b.s - flange_a.s;
          flange_b.f = f;
          flange_a.f = -f;
        end PartialCompliant;
        partial model PartialCompliantWithRelativeStates "Base model for the compliant connection of two translational 1-dim. shaft flanges where the relative position and relative velocities are used as states"
          parameter StateSelect stateSelect = StateSelect.prefer "Priority to use s_rel and v_rel as states";
          parameter Modelica.Units.SI.Distance s_nominal = 1e-4 "Nominal value of s_rel (used for scaling)";
          Modelica.Units.SI.Position s_rel(start = 0, stateSelect = stateSelect, nominal = s_nominal) "Relative distance (= flange_b.s - flange_a.s)";
          Modelica.Units.SI.Velocity v_rel(start = 0, stateSelect = stateSelect) "Relative velocity (= der(s_rel))";
          Modelica.Units.SI.Force f "Forces between flanges (= flange_b.f)";
          extends Translational.Interfaces.PartialTwoFlanges;
        equation
          s_rel = flange_b.s - flange_a.s;
          v_rel = der(s_rel);
          flange_b.f = f;
          flange_a.f = -f;
        end PartialCompliantWithRelativeStates;
        partial model PartialElementaryOneFlangeAndSupport2 "Partial model for a component with one translational 1-dim. shaft flange and a support used for textual modeling, i.e., for elementary models"
          parameter Boolean useSupport = false "= true, if support flange enabled, otherwise implicitly grounded";
          Modelica.Units.SI.Length s "Distance between flange and support (= flange.s - support.s)";
          Flange_b flange "Flange of component";
          Support support(s = s_support, f = -flange.f) if useSupport "Support/housing of component";
        protected
          Modelica.Units.SI.Length s_support "Absolute position of support flange";
        equation
          s = flange.s - s_support;
          if not useSupport then
            s_support = 0;
          end if;
        end PartialElementaryOneFlangeAndSupport2;
        partial model PartialAbsoluteSensor "Device to measure a single absolute flange variable"
          Flange_a flange "Flange to be measured (flange axis directed in to cut plane, e. g. from left to right)";
        equation
          0 = flange.f;
        end PartialAbsoluteSensor;
        partial model PartialRelativeSensor "Device to measure a single relative variable between two flanges"
          extends Translational.Interfaces.PartialTwoFlanges;
        equation
          0 = flange_a.f + flange_b.f;
        end PartialRelativeSensor;
      end Interfaces;
      package Components
        model IdealGearR2T "Gearbox transforming rotational into translational motion"
          extends Modelica.Mechanics.Rotational.Components.IdealGearR2T;
        end IdealGearR2T;
        model Fixed "Fixed flange"
          parameter Modelica.Units.SI.Position s0 = 0 "Fixed offset position of housing";
          Interfaces.Flange_b flange;
        equation
          flange.s = s0;
        end Fixed;
        model Mass "Sliding mass with inertia"
          parameter Modelica.Units.SI.Mass m(min = 0, start = 1) "Mass of the sliding mass";
          parameter StateSelect stateSelect = StateSelect.default "Priority to use s and v as states";
          extends Translational.Interfaces.PartialRigid(L = 0, s(start = 0, stateSelect = stateSelect));
          Modelica.Units.SI.Velocity v(start = 0, stateSelect = stateSelect) "Absolute velocity of component";
          Modelica.Units.SI.Acceleration a(start = 0) "Absolute acceleration of component";
        equation
          v = der(s);
          a = der(v);
          m*a = flange_a.f + flange_b.f;
        end Mass;
        model Rod "Rod without inertia"
          extends Translational.Interfaces.PartialRigid;
        equation
          0 = flange_a.f + flange_b.f;
        end Rod;
        model Spring "Linear 1D translational spring"
          extends Translational.Interfaces.PartialCompliant;
          parameter Modelica.Units.SI.TranslationalSpringConstant c(final min = 0, start = 1) "Spring constant";
          parameter Modelica.Units.SI.Distance s_rel0 = 0 "Unstretched spring length";
        equation
          f = c*(s_rel - s_rel0);
        end Spring;
        model Damper "Linear 1D translational damper"
          extends Translational.Interfaces.PartialCompliantWithRelativeStates;
          parameter Modelica.Units.SI.TranslationalDampingConstant d(final min = 0, start = 0) "Damping constant";
          extends Modelica.Thermal.HeatTransfer.Interfaces.PartialElementaryConditionalHeatPortWithoutT;
        equation
          f = d*v_rel;
          lossPower = f*v_rel;
        end Damper;
        model SpringDamper "Linear 1D translational spring and damper in parallel"
          extends Translational.Interfaces.PartialCompliantWithRelativeStates;
          parameter Modelica.Units.SI.TranslationalSpringConstant c(final min = 0, start = 1) "Spring constant";
          parameter Modelica.Units.SI.TranslationalDampingConstant d(final min = 0, start = 1) "Damping constant";
          parameter Modelica.Units.SI.Position s_rel0 = 0 "Unstretched spring length";
          extends Modelica.Thermal.HeatTransfer.Interfaces.PartialElementaryConditionalHeatPortWithoutT;
        protected
          Modelica.Units.SI.Force f_c "Spring force";
          Modelica.Units.SI.Force f_d "Linear damping force";
        equation
          f_c = c*(s_rel - s_rel0);
          f_d = d*v_rel;
          f = f_c + f_d;
          lossPower = f_d*v_rel;
        end SpringDamper;
      end Components;
      package Sources
        model Force "External force acting on a drive train element as input signal"
          extends Modelica.Mechanics.Translational.Interfaces.PartialElementaryOneFlangeAndSupport2;
          Modelica.Blocks.Interfaces.RealInput f(unit = "N") "Driving force as input signal";
        equation
          flange.f = -f;
        end Force;
        model ConstantForce "Constant force, not dependent on speed"
          extends Modelica.Mechanics.Translational.Interfaces.PartialElementaryOneFlangeAndSupport2;
          parameter Modelica.Units.SI.Force f_constant "Nominal force (if negative, force is acting as load in positive direction of motion)";
          Modelica.Units.SI.Velocity v "Velocity of flange with respect to support (= der(s))";
          Modelica.Units.SI.Force f "Accelerating force acting at flange (= -flange.f)";
        equation
          v = der(s);
          f = -flange.f;
          f = f_constant;
        end ConstantForce;
      end Sources;
      package Sensors
        model PositionSensor "Ideal sensor to measure the absolute position"
          extends Translational.Interfaces.PartialAbsoluteSensor;
          Modelica.Blocks.Interfaces.RealOutput s(unit = "m") "Absolute position of flange as output signal";
        equation
          s = flange.s;
        end PositionSensor;
        model SpeedSensor "Ideal sensor to measure the absolute velocity"
          extends Translational.Interfaces.PartialAbsoluteSensor;
          Modelica.Blocks.Interfaces.RealOutput v(unit = "m/s") "Absolute velocity of flange as output signal";
        equation
          v = der(flange.s);
        end SpeedSensor;
        model ForceSensor "Ideal sensor to measure the force between two flanges"
          extends Translational.Interfaces.PartialRelativeSensor;
          Modelica.Blocks.Interfaces.RealOutput f(unit = "N") "Force in flange_a and flange_b (f = flange_a.f = -flange_b.f)";
        equation
          flange_a.s = flange_b.s;
          flange_a.f = f;
        end ForceSensor;
      end Sensors;
    end Translational;
  end Mechanics;
  package Blocks
    import Modelica.Units.SI;
    package Interfaces
      connector RealInput = input Real "'input Real' as connector";
      connector RealOutput = output Real "'output Real' as connector";
      partial block SO "Single Output continuous control block"
        RealOutput y "Connector of Real output signal";
      end SO;
      partial block SISO "Single Input Single Output continuous control block"
        RealInput u "Connector of Real input signal";
        RealOutput y "Connector of Real output signal";
      end SISO;
      partial block SI2SO "2 Single Input / 1 Single Output continuous control block"
        RealInput u1 "Connector of Real input signal 1";
        RealInput u2 "Connector of Real input signal 2";
        RealOutput y "Connector of Real output signal";
      end SI2SO;
      partial block SignalSource "Base class for continuous signal source"
        extends SO;
        parameter Real offset = 0 "Offset of output signal y";
        parameter Modelica.Units.SI.Time startTime = 0 "Output y = offset for time < startTime";
      end SignalSource;
    end Interfaces;
    package Sources
      block Constant "Generate constant signal of type Real"
        parameter Real k(start = 1) "Constant output value";
        extends Interfaces.SO;
      equation
        y = k;
      end Constant;
      block Step "Generate step signal of type Real"
        parameter Real height = 1 "Height of step";
        extends Interfaces.SignalSource;
      equation
        y = offset + (if time < startTime then 0 else height);
      end Step;
      block Ramp "Generate ramp signal"
        parameter Real height = 1 "Height of ramps";
        parameter Modelica.Units.SI.Time duration(min = 0.0, start = 2) "Duration of ramp (= 0.0 gives a Step)";
        extends Interfaces.SignalSource;
      equation
        y = offset + (if time < startTime then 0 else if time < (startTime + duration) then (time - startTime)*height/duration else height);
      end Ramp;
      block Sine "Generate sine signal"
        import Modelica.Constants.pi;
        parameter Real amplitude = 1 "Amplitude of sine wave";
        parameter Modelica.Units.SI.Frequency f(start = 1) "Frequency of sine wave";
        parameter Modelica.Units.SI.Angle phase = 0 "Phase of sine wave";
        extends Interfaces.SignalSource;
      equation
        y = offset + (if time < startTime then 0 else amplitude*Modelica.Math.sin(2*pi*f*(time - startTime) + phase));
      end Sine;
    end Sources;
    package Math
      block Sin "Output the sine of the input"
        extends Interfaces.SISO;
      equation
        y = Modelica.Math.sin(u);
      end Sin;
      block Gain "Output the product of a gain value with the input signal"
        parameter Real k(start = 1) "Gain value multiplied with input signal";
        Interfaces.RealInput u "Input signal connector";
        Interfaces.RealOutput y "Output signal connector";
      equation
        y = k*u;
      end Gain;
      block Feedback "Output difference between commanded and feedback input"
        Interfaces.RealInput u1 "Commanded input";
        Interfaces.RealInput u2 "Feedback input";
        Interfaces.RealOutput y "Output signal connector";
      equation
        y = u1 - u2;
      end Feedback;
      block Add "Output the sum of the two inputs"
        extends Interfaces.SI2SO;
        parameter Real k1 = +1 "Gain of input signal 1";
        parameter Real k2 = +1 "Gain of input signal 2";
      equation
        y = k1*u1 + k2*u2;
      end Add;
      block Product "Output product of the two inputs"
        extends Interfaces.SI2SO;
      equation
        y = u1*u2;
      end Product;
      block Add3 "Output the sum of the three inputs"
        parameter Real k1 = +1 "Gain of input signal 1";
        parameter Real k2 = +1 "Gain of input signal 2";
        parameter Real k3 = +1 "Gain of input signal 3";
        Interfaces.RealInput u1 "Connector 1 of Real input signals";
        Interfaces.RealInput u2 "Connector 2 of Real input signals";
        Interfaces.RealInput u3 "Connector 3 of Real input signals";
        Interfaces.RealOutput y "Connector of Real output signals";
      equation
        y = k1*u1 + k2*u2 + k3*u3;
      end Add3;
      block Division "Output first input divided by second input"
        extends Interfaces.SI2SO;
      equation
        y = u1/u2;
      end Division;
    end Math;
    package Continuous
      block Integrator "Output the integral of the input signal with optional reset (MSL 4.0's initType = InitialState: y starts at y_start)"
        parameter Real k(unit = "1") = 1 "Integrator gain";
        parameter Real y_start = 0 "Initial or guess value of output (= state)";
        extends Interfaces.SISO(y(start = y_start));
      initial equation
        y = y_start;
      equation
        der(y) = k*u;
      end Integrator;
      block FirstOrder "First order transfer function block (= 1 pole; MSL 4.0's initType = InitialState)"
        parameter Real k(unit = "1") = 1 "Gain";
        parameter Modelica.Units.SI.Time T(start = 1) "Time Constant";
        parameter Real y_start = 0 "Initial or guess value of output (= state)";
        extends Interfaces.SISO(y(start = y_start));
      initial equation
        y = y_start;
      equation
        der(y) = (k*u - y)/T;
      end FirstOrder;
      block PI "Proportional-Integral controller (MSL 4.0's initType = InitialState: x starts at x_start)"
        parameter Real k(unit = "1") = 1 "Gain";
        parameter Modelica.Units.SI.Time T(start = 1, min = Modelica.Constants.small) "Time Constant (T>0 required)";
        parameter Real x_start = 0 "Initial or guess value of state";
        parameter Real y_start = 0 "Initial value of output";
        extends Interfaces.SISO;
        output Real x(start = x_start) "State of block";
      initial equation
        x = x_start;
      equation
        der(x) = u/T;
        y = k*(x + u);
      end PI;
    end Continuous;
    package Nonlinear
      block Limiter "Limit the range of a signal"
        parameter Real uMax(start = 1) "Upper limits of input signals";
        parameter Real uMin = -uMax "Lower limits of input signals";
        parameter Boolean strict = false "= true, if strict limits with noEvent(..)";
        extends Interfaces.SISO;
      equation
        assert(uMax >= uMin, "Limiter: Limits must be consistent (uMax >= uMin)");
        if strict then
          y = homotopy(actual = smooth(0, noEvent(if u > uMax then uMax else if u < uMin then uMin else u)), simplified = u);
        else
          y = homotopy(actual = smooth(0, if u > uMax then uMax else if u < uMin then uMin else u), simplified = u);
        end if;
      end Limiter;
    end Nonlinear;
  end Blocks;
end Modelica;
