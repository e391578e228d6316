model VdP "Van der Pol with an algebraic helper and a steady parameter chain"
  parameter Real mu = 1.5;
  parameter Real k = 2*mu;
  Real x(start = 2, fixed = true);
  Real y(start = 0, fixed = true);
  Real z;
equation
  z = mu*(1 - x^2);
  der(x) = y;
  der(y) = z*y - x + 0.1*k*sin(time);
  annotation(experiment(StopTime = 10, Interval = 0.01));
end VdP;
