//! Units and dimensions. The language has units; inside the compiler every quantity is
//! SI (metres, radians, seconds) in `f64`, converted once when a literal is evaluated.

use std::fmt;

#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Unit {
    Millimetre,
    Centimetre,
    Metre,
    Inch,
    /// LEGO stud pitch, 8 mm.
    Stud,
    /// LEGO plate height, 3.2 mm.
    Plate,
    /// LEGO brick height, 9.6 mm.
    Brick,
    /// LDraw unit, 0.4 mm.
    Ldu,
    Degree,
    Radian,
    Second,
    Millisecond,
    Percent,
}

impl Unit {
    pub const ALL: &'static [Unit] = &[
        Unit::Millimetre,
        Unit::Centimetre,
        Unit::Metre,
        Unit::Inch,
        Unit::Stud,
        Unit::Plate,
        Unit::Brick,
        Unit::Ldu,
        Unit::Degree,
        Unit::Radian,
        Unit::Second,
        Unit::Millisecond,
        Unit::Percent,
    ];

    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Millimetre => "mm",
            Unit::Centimetre => "cm",
            Unit::Metre => "m",
            Unit::Inch => "in",
            Unit::Stud => "stud",
            Unit::Plate => "plate",
            Unit::Brick => "brick",
            Unit::Ldu => "ldu",
            Unit::Degree => "deg",
            Unit::Radian => "rad",
            Unit::Second => "s",
            Unit::Millisecond => "ms",
            Unit::Percent => "%",
        }
    }

    pub fn from_symbol(text: &str) -> Option<Unit> {
        Unit::ALL.iter().copied().find(|u| u.symbol() == text)
    }

    /// The unit a word that is none most likely means: one spelt out or in the plural
    /// (`degrees`, `studs`, `MM`), or a symbol or name with a typo (`dgr`, `mmm`). `None`
    /// when no unit is that close.
    pub fn nearest(word: &str) -> Option<Unit> {
        const NAMES: &[(&str, Unit)] = &[
            ("millimetre", Unit::Millimetre),
            ("millimeter", Unit::Millimetre),
            ("centimetre", Unit::Centimetre),
            ("centimeter", Unit::Centimetre),
            ("metre", Unit::Metre),
            ("meter", Unit::Metre),
            ("inch", Unit::Inch),
            ("degree", Unit::Degree),
            ("radian", Unit::Radian),
            ("second", Unit::Second),
            ("sec", Unit::Second),
            ("millisecond", Unit::Millisecond),
            ("msec", Unit::Millisecond),
            ("percent", Unit::Percent),
        ];
        let spellings = || Unit::ALL.iter().map(|u| (u.symbol(), *u)).chain(NAMES.iter().copied());
        let lower = word.to_ascii_lowercase();
        let singulars = [Some(lower.as_str()), lower.strip_suffix('s'), lower.strip_suffix("es")];
        if let Some(unit) =
            singulars.iter().flatten().find_map(|w| spellings().find(|(s, _)| s == w).map(|(_, unit)| unit))
        {
            return Some(unit);
        }
        // One edit in a word of two letters, two in a longer one: `dgr` is `deg` with one
        // letter changed and one moved.
        let allowed = match lower.chars().count() {
            0 | 1 => return None,
            2 => 1,
            _ => 2,
        };
        let mut best: Option<(usize, f64, Unit)> = None;
        for (spelling, unit) in spellings() {
            let distance = strsim::osa_distance(&lower, spelling);
            let likeness = strsim::jaro_winkler(&lower, spelling);
            let better = match best {
                None => true,
                Some((d, l, _)) => distance < d || (distance == d && likeness > l),
            };
            if distance <= allowed && better {
                best = Some((distance, likeness, unit));
            }
        }
        best.map(|(_, _, unit)| unit)
    }

    /// How many SI units one of this unit is.
    pub fn to_si(self) -> f64 {
        match self {
            Unit::Millimetre => 1e-3,
            Unit::Centimetre => 1e-2,
            Unit::Metre => 1.0,
            Unit::Inch => 0.0254,
            Unit::Stud => 8e-3,
            Unit::Plate => 3.2e-3,
            Unit::Brick => 9.6e-3,
            Unit::Ldu => 0.4e-3,
            Unit::Degree => std::f64::consts::PI / 180.0,
            Unit::Radian => 1.0,
            Unit::Second => 1.0,
            Unit::Millisecond => 1e-3,
            Unit::Percent => 1e-2,
        }
    }

    pub fn dim(self) -> Dim {
        match self {
            Unit::Millimetre
            | Unit::Centimetre
            | Unit::Metre
            | Unit::Inch
            | Unit::Stud
            | Unit::Plate
            | Unit::Brick
            | Unit::Ldu => Dim::LENGTH,
            Unit::Degree | Unit::Radian => Dim::ANGLE,
            Unit::Second | Unit::Millisecond => Dim::TIME,
            Unit::Percent => Dim::COUNT,
        }
    }
}

/// A physical dimension as exponents of length, angle and time. Counts (and ratios)
/// are dimensionless.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Dim {
    pub length: i8,
    pub angle: i8,
    pub time: i8,
}

impl Dim {
    pub const COUNT: Dim = Dim { length: 0, angle: 0, time: 0 };
    pub const LENGTH: Dim = Dim { length: 1, angle: 0, time: 0 };
    pub const ANGLE: Dim = Dim { length: 0, angle: 1, time: 0 };
    pub const TIME: Dim = Dim { length: 0, angle: 0, time: 1 };

    /// The name of the dimension for messages: "a length", "an angle".
    pub fn described(self) -> String {
        match self {
            Dim::COUNT => "a plain number".to_string(),
            Dim::LENGTH => "a length".to_string(),
            Dim::ANGLE => "an angle".to_string(),
            Dim::TIME => "a time".to_string(),
            other => format!("a quantity of dimension {other}"),
        }
    }

    /// The SI unit a quantity of this dimension is kept in: "m", "rad", "s", or "" for a
    /// plain number.
    pub fn si_unit(self) -> &'static str {
        match self {
            Dim::LENGTH => "m",
            Dim::ANGLE => "rad",
            Dim::TIME => "s",
            _ => "",
        }
    }

    /// Units a user may write for this dimension, for help lines.
    pub fn example_units(self) -> &'static str {
        match self {
            Dim::LENGTH => "mm, cm, m, in, stud, plate, brick or ldu",
            Dim::ANGLE => "deg or rad",
            Dim::TIME => "s or ms",
            _ => "no unit",
        }
    }
}

impl std::ops::Mul for Dim {
    type Output = Dim;

    fn mul(self, other: Dim) -> Dim {
        Dim { length: self.length + other.length, angle: self.angle + other.angle, time: self.time + other.time }
    }
}

impl std::ops::Div for Dim {
    type Output = Dim;

    fn div(self, other: Dim) -> Dim {
        Dim { length: self.length - other.length, angle: self.angle - other.angle, time: self.time - other.time }
    }
}

impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        for (name, exp) in [("length", self.length), ("angle", self.angle), ("time", self.time)] {
            match exp {
                0 => {}
                1 => parts.push(name.to_string()),
                e => parts.push(format!("{name}^{e}")),
            }
        }
        if parts.is_empty() { f.write_str("1") } else { f.write_str(&parts.join("·")) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lego_units_are_si() {
        assert!((Unit::Stud.to_si() - 0.008).abs() < 1e-15);
        assert!((3.0 * Unit::Plate.to_si() - Unit::Brick.to_si()).abs() < 1e-15);
        assert!((20.0 * Unit::Ldu.to_si() - Unit::Stud.to_si()).abs() < 1e-15);
        assert_eq!(Unit::from_symbol("deg"), Some(Unit::Degree));
    }

    #[test]
    fn a_word_that_is_no_unit_finds_the_unit_it_means() {
        for (word, unit) in [
            ("dgr", Unit::Degree),
            ("mmm", Unit::Millimetre),
            ("studd", Unit::Stud),
            ("degrees", Unit::Degree),
            ("studs", Unit::Stud),
            ("inches", Unit::Inch),
            ("MM", Unit::Millimetre),
            ("millimeters", Unit::Millimetre),
            ("plaet", Unit::Plate),
            ("secs", Unit::Second),
        ] {
            assert_eq!(Unit::nearest(word), Some(unit), "{word}");
        }
        for word in ["x", "gripper", "xyzzy", "q7"] {
            assert_eq!(Unit::nearest(word), None, "{word}");
        }
    }

    #[test]
    fn dimensions_multiply() {
        assert_eq!(Dim::LENGTH / Dim::LENGTH, Dim::COUNT);
        assert_eq!((Dim::LENGTH * Dim::LENGTH).to_string(), "length^2");
    }
}
