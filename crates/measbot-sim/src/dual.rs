//! Forward-mode dual numbers: one model code path yields both the right-hand side f(x, u) and
//! exact directional derivatives J·v (no finite differences, no hand-written Jacobians).

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// A number type the model equations are written over: `f64` for values, [`Dual`] for derivatives.
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> + AddAssign + From<f64>
{
    /// The real part.
    fn re(self) -> f64;
    /// Tangent.
    fn tan(self) -> Self;
    /// Arctangent.
    fn atan(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Clamps into [lo, hi]; the derivative is zero where the clamp is active.
    fn clamp_to(self, lo: f64, hi: f64) -> Self;
}

impl Real for f64 {
    fn re(self) -> f64 {
        self
    }
    fn tan(self) -> Self {
        f64::tan(self)
    }
    fn atan(self) -> Self {
        f64::atan(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn clamp_to(self, lo: f64, hi: f64) -> Self {
        self.clamp(lo, hi)
    }
}

/// Value and derivative along one direction: a + b·ε with ε² = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual {
    /// Value.
    pub v: f64,
    /// Directional derivative.
    pub d: f64,
}

impl Dual {
    /// A dual number with value `v` and derivative `d`.
    pub fn new(v: f64, d: f64) -> Self {
        Self { v, d }
    }
}

impl From<f64> for Dual {
    fn from(v: f64) -> Self {
        Dual { v, d: 0.0 }
    }
}
impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual::new(self.v + o.v, self.d + o.d)
    }
}
impl AddAssign for Dual {
    fn add_assign(&mut self, o: Dual) {
        self.v += o.v;
        self.d += o.d;
    }
}
impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual::new(self.v - o.v, self.d - o.d)
    }
}
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual::new(self.v * o.v, self.d * o.v + self.v * o.d)
    }
}
impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        Dual::new(self.v / o.v, (self.d * o.v - self.v * o.d) / (o.v * o.v))
    }
}
impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual::new(-self.v, -self.d)
    }
}

impl Real for Dual {
    fn re(self) -> f64 {
        self.v
    }
    fn tan(self) -> Self {
        let t = self.v.tan();
        Dual::new(t, self.d * (1.0 + t * t))
    }
    fn atan(self) -> Self {
        Dual::new(self.v.atan(), self.d / (1.0 + self.v * self.v))
    }
    fn sin(self) -> Self {
        Dual::new(self.v.sin(), self.d * self.v.cos())
    }
    fn clamp_to(self, lo: f64, hi: f64) -> Self {
        if self.v < lo {
            Dual::new(lo, 0.0)
        } else if self.v > hi {
            Dual::new(hi, 0.0)
        } else {
            self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_closed_forms() {
        let x = Dual::new(0.3, 1.0);
        assert!((x.tan().d - 1.0 / 0.3f64.cos().powi(2)).abs() < 1e-14);
        assert!((x.atan().d - 1.0 / (1.0 + 0.09)).abs() < 1e-14);
        assert!(((x * x / (x + Dual::from(1.0))).d - (0.6 * 1.3 - 0.09) / 1.69).abs() < 1e-14);
        assert_eq!(Dual::new(5.0, 1.0).clamp_to(-1.0, 1.0), Dual::new(1.0, 0.0));
    }
}
