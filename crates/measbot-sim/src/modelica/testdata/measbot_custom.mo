within Measbot;
package Custom "Models with their own equations"
  type Voltage = Real(final quantity = "ElectricPotential", final unit = "V") "A voltage";
  type Mode = enumeration(Current "current step", Voltage, Free "free run") "Excitation";
  connector Pin "Electrical pin"
    Real v "Potential";
    flow Real i "Current";
  end Pin;
  record MotorData "Data sheet"
    constant Real kt = 0.0533;
    parameter Real[2] limits = {-10, 10};
  end MotorData;
  function saturate "Limit a value"
    input Real x;
    input Real lo = -1;
    input Real hi = 1;
    output Real y;
  protected
    Real t;
  algorithm
    t := x;
    if t > hi then
      t := hi;
    elseif t < lo then
      t := lo;
    end if;
    y := t;
  end saturate;
  model NonlinearInductor "Inductance falling with the current"
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Real L0 = 4.6e-3;
    parameter Real k1 = 0.2, k2 = 3;
    Real phi "Flux linkage";
    Real Lvar;
  equation
    Lvar = L(i);
    v = L(i)*der(i);
    phi = k1*atan(k2*i);
    assert(Lvar > 0, "inductance must stay positive");
  end NonlinearInductor;
  partial model Base
    Pin p, n;
    Real x[3](each start = 0);
    discrete Integer count(start = 0);
    Boolean on = time > 0.5 and not time > 2 or false;
  initial equation
    x = {1, 2, 3};
  equation
    for j in 1:3 loop
      der(x[j]) = -x[j] + (if on then 1 else 0);
    end for;
    when sample(0, 0.1) then
      count = pre(count) + 1;
    elsewhen terminal() then
      count = 0;
    end when;
    if on then
      p.v - n.v = 10;
    else
      p.i = 0;
    end if;
    p.i + n.i = 0;
  end Base;
  model Uses
    extends Base(x(each fixed = true));
    final parameter Real m[2, 2] = [1, 2; 3, 4];
    parameter Real sel = m[end, 1] + m[1, :]*{1, 1};
    inner outer Real shared;
    replaceable model M = NonlinearInductor(L0 = 1e-3);
    output Real y = -2^2 + (-2)^2 - 2^(-1) + (a - (b - c)) / (d*e) "precedence";
    Real a, b, c, d = 1, e = 2;
  algorithm
    while a < 1 loop
      a := a + 0.1;
      break;
    end while;
    for i in 1:2:9, k loop
      saturate(a);
    end for;
    return;
  end Uses;
end Custom;
