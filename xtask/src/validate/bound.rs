//! Bounds of the validation checks, written once as data: the number a check tests and the
//! words the report states it in both come from one [`Bound`].

use std::fmt::Display;

/// How a [`Bound`] tests a value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Test {
    /// |value − target| ≤ tolerance.
    Within,
    /// |value / target − 1| ≤ tolerance / 100 (the tolerance in percent of the target).
    Relative,
    /// value ≤ target.
    AtMost,
    /// value < target.
    Below,
    /// value ≥ target.
    AtLeast,
    /// value = target (a count).
    Equal,
}

/// A bound a validation case checks: its name, the number(s) and the unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// What is bounded (the subject of the report's sentence).
    pub name: &'static str,
    /// How the value is tested.
    pub test: Test,
    /// The target, the limit or the reference value.
    pub target: f64,
    /// The tolerance ([`Test::Within`]: in `unit`; [`Test::Relative`]: in percent; else unused).
    pub tolerance: f64,
    /// The unit of the target and the tolerance ("" if none).
    pub unit: &'static str,
}

impl Bound {
    /// |value − target| ≤ tolerance.
    pub const fn within(
        name: &'static str,
        target: f64,
        tolerance: f64,
        unit: &'static str,
    ) -> Self {
        Bound {
            name,
            test: Test::Within,
            target,
            tolerance,
            unit,
        }
    }

    /// |value / target − 1| ≤ percent / 100.
    pub const fn relative(name: &'static str, target: f64, percent: f64) -> Self {
        Bound {
            name,
            test: Test::Relative,
            target,
            tolerance: percent,
            unit: "",
        }
    }

    /// value ≤ max.
    pub const fn at_most(name: &'static str, max: f64, unit: &'static str) -> Self {
        Bound {
            name,
            test: Test::AtMost,
            target: max,
            tolerance: 0.0,
            unit,
        }
    }

    /// value < max.
    pub const fn below(name: &'static str, max: f64, unit: &'static str) -> Self {
        Bound {
            name,
            test: Test::Below,
            target: max,
            tolerance: 0.0,
            unit,
        }
    }

    /// value ≥ min.
    pub const fn at_least(name: &'static str, min: f64, unit: &'static str) -> Self {
        Bound {
            name,
            test: Test::AtLeast,
            target: min,
            tolerance: 0.0,
            unit,
        }
    }

    /// value = count.
    pub const fn equal(name: &'static str, count: f64) -> Self {
        Bound {
            name,
            test: Test::Equal,
            target: count,
            tolerance: 0.0,
            unit: "",
        }
    }

    /// Whether `value` meets the bound (NaN never does).
    pub fn check(&self, value: f64) -> bool {
        match self.test {
            Test::Within => (value - self.target).abs() <= self.tolerance,
            Test::Relative => (value / self.target - 1.0).abs() <= self.tolerance / 100.0,
            Test::AtMost => value <= self.target,
            Test::Below => value < self.target,
            Test::AtLeast => value >= self.target,
            Test::Equal => value == self.target,
        }
    }

    /// The bound without its name: "within ±5 %", "within 3 % of 0.2417", "≤ 0.15", "< 1 %".
    pub fn limit(&self) -> String {
        match self.test {
            Test::Within if self.target == 0.0 => {
                format!("within ±{}", self.with_unit(self.tolerance))
            }
            Test::Within => format!(
                "within ±{} of {}",
                self.with_unit(self.tolerance),
                self.with_unit(self.target)
            ),
            Test::Relative => format!("within {} % of {}", self.tolerance, self.target),
            Test::AtMost => format!("≤ {}", self.with_unit(self.target)),
            Test::Below => format!("< {}", self.with_unit(self.target)),
            Test::AtLeast => format!("≥ {}", self.with_unit(self.target)),
            Test::Equal => format!("= {}", self.with_unit(self.target)),
        }
    }

    /// A target with its tolerance, as "0.2417 ± 3 %" ([`Test::Within`], [`Test::Relative`];
    /// the others as [`Bound::limit`]).
    pub fn plus_minus(&self) -> String {
        match self.test {
            Test::Within => format!("{} ± {}", self.target, self.with_unit(self.tolerance)),
            Test::Relative => format!("{} ± {} %", self.target, self.tolerance),
            _ => self.limit(),
        }
    }

    /// The bound with its name: "u_max within 3 % of 0.2417".
    pub fn describe(&self) -> String {
        format!("{} {}", self.name, self.limit())
    }

    /// The tolerance (or the limit) alone, as "±5 %" or "≤ 0.5".
    pub fn short(&self) -> String {
        match self.test {
            Test::Within if self.target == 0.0 => format!("±{}", self.with_unit(self.tolerance)),
            _ => self.limit(),
        }
    }

    fn with_unit(&self, v: impl Display) -> String {
        if self.unit.is_empty() {
            format!("{v}")
        } else {
            format!("{v} {}", self.unit)
        }
    }
}

/// A bound at the two resolutions: the case file's (`--full`) and the coarse CI run's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ByResolution {
    /// At the case file's resolution (`--full`).
    pub full: Bound,
    /// At the coarse (CI) resolution.
    pub coarse: Bound,
}

impl ByResolution {
    /// The bound of this resolution.
    pub fn at(&self, full: bool) -> &Bound {
        if full {
            &self.full
        } else {
            &self.coarse
        }
    }

    /// Both, for a metric's target: "≤ 0.15 at --full; CI coarse ≤ 0.5" (`extra`, if not
    /// empty, in parentheses after "--full").
    pub fn targets(&self, extra: &str) -> String {
        let extra = if extra.is_empty() {
            String::new()
        } else {
            format!(" ({extra})")
        };
        format!(
            "{} at --full{extra}; CI coarse {}",
            self.full.limit(),
            self.coarse.short()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_match_the_hand_written_comparisons() {
        let rel = Bound::relative("u_max", 0.2417, 3.0);
        for v in [0.2, 0.234, 0.2345, 0.249, 0.2489, 0.25, f64::NAN] {
            assert_eq!(rel.check(v), (v / 0.2417 - 1.0).abs() <= 0.03, "{v}");
        }
        assert_eq!(3.0 / 100.0, 0.03);
        assert_eq!(10.0 / 100.0, 0.10);
        assert_eq!(2.0 / 100.0, 0.02);
        let w = Bound::within("error", 0.0, 5.0, "%");
        assert!(w.check(-5.0) && w.check(5.0) && !w.check(5.01) && !w.check(f64::NAN));
        assert!(Bound::below("v", 1.0, "%").check(0.99) && !Bound::below("v", 1.0, "%").check(1.0));
        assert!(Bound::at_least("c", 0.95, "").check(0.95));
        assert!(Bound::at_most("m", 0.15, "").check(0.15));
    }

    #[test]
    fn descriptions_come_from_the_numbers() {
        assert_eq!(Bound::within("e", 0.0, 5.0, "%").limit(), "within ±5 %");
        assert_eq!(
            Bound::relative("u_max", 0.2417, 3.0).describe(),
            "u_max within 3 % of 0.2417"
        );
        assert_eq!(Bound::below("v", 1.0, "%").limit(), "< 1 %");
        assert_eq!(
            Bound::relative("u", 0.924, 10.0).plus_minus(),
            "0.924 ± 10 %"
        );
        assert_eq!(Bound::at_most("m", 0.07, "R").limit(), "≤ 0.07 R");
        let b = ByResolution {
            full: Bound::within("e", 0.0, 5.0, "%"),
            coarse: Bound::within("e", 0.0, 20.0, "%"),
        };
        assert_eq!(
            b.targets("R/dx ≥ 20"),
            "within ±5 % at --full (R/dx ≥ 20); CI coarse ±20 %"
        );
        assert_eq!(b.at(false).tolerance, 20.0);
    }
}
