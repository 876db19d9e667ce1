//! Formulas of position and time in scenarios: initial fields of x and y,
//! load histories of t, parsed once by [exmex](https://docs.rs/exmex).
//!
//! The syntax: numbers (`2`, `0.5`, `1e-3`), the variables the place allows
//! (`x`, `y` in m; `t` in s), `pi`, `+ - * / ^` with the usual precedence,
//! parentheses, and the functions `sin cos tan asin acos atan sinh cosh
//! tanh exp ln log10 sqrt abs signum floor ceil`. Everything is a 64-bit
//! float: `1/2` is 0.5.

use exmex::prelude::*;
use exmex::{literal_matcher_from_pattern, FloatOpsFactory, MatchLiteral};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

// Numbers in decimal and scientific notation (`4.0e5`, `1e-3`): exmex's own
// matcher reads no exponent.
literal_matcher_from_pattern!(Decimal, r"^(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?");

/// A parsed expression of f64 with the float operators and decimal numbers.
type Expression = FlatEx<f64, FloatOpsFactory<f64>, Decimal>;

/// A parsed formula and its text.
#[derive(Clone)]
pub struct Formula {
    text: String,
    /// Boxed: a parsed expression is large, and most values are numbers.
    expression: Box<Expression>,
}

impl std::fmt::Debug for Formula {
    /// `Formula("text")`: the text determines the expression.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Formula").field(&self.text).finish()
    }
}

impl PartialEq for Formula {
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text
    }
}

impl Formula {
    /// Parses `text`; the error says what does not parse.
    pub fn parse(text: &str) -> Result<Self, String> {
        let expression =
            Expression::parse(text).map_err(|e| format!("`{text}` does not parse: {e}"))?;
        Ok(Self {
            text: text.to_string(),
            expression: Box::new(expression),
        })
    }

    /// The text as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Checks that the formula reads only the variables `allowed` (and `pi`).
    pub fn check_variables(&self, allowed: &[&str]) -> Result<(), String> {
        match self
            .expression
            .var_names()
            .iter()
            .find(|v| v.as_str() != "pi" && !allowed.contains(&v.as_str()))
        {
            Some(unknown) => Err(format!(
                "`{}` uses the unknown variable `{unknown}`; it may use {} and pi",
                self.text,
                allowed
                    .iter()
                    .map(|v| format!("`{v}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            None => Ok(()),
        }
    }

    /// The value with the variables `values` (name, value); a variable not
    /// given is 0 (a checked formula reads only those given).
    pub fn eval(&self, values: &[(&str, f64)]) -> f64 {
        let args: Vec<f64> = self
            .expression
            .var_names()
            .iter()
            .map(|name| match name.as_str() {
                "pi" => std::f64::consts::PI,
                name => values.iter().find(|(n, _)| *n == name).map_or(0.0, |v| v.1),
            })
            .collect();
        self.expression.eval(&args).unwrap_or(f64::NAN)
    }
}

impl Serialize for Formula {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.text)
    }
}

impl<'de> Deserialize<'de> for Formula {
    fn deserialize<De: Deserializer<'de>>(deserializer: De) -> Result<Self, De::Error> {
        let text = String::deserialize(deserializer)?;
        Formula::parse(&text).map_err(serde::de::Error::custom)
    }
}

/// A number, or a formula.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A constant.
    Number(f64),
    /// A formula.
    Formula(Formula),
}

impl<'de> Deserialize<'de> for Value {
    /// A number, or a string that parses as a formula (its error says why
    /// not).
    fn deserialize<De: Deserializer<'de>>(deserializer: De) -> Result<Self, De::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Given {
            Number(f64),
            Text(String),
        }
        match Given::deserialize(deserializer)? {
            Given::Number(v) => Ok(Value::Number(v)),
            Given::Text(text) => Formula::parse(&text)
                .map(Value::Formula)
                .map_err(serde::de::Error::custom),
        }
    }
}

impl Default for Value {
    fn default() -> Self {
        Value::Number(0.0)
    }
}

impl Value {
    /// The value with the variables `values`.
    pub fn eval(&self, values: &[(&str, f64)]) -> f64 {
        match self {
            Value::Number(v) => *v,
            Value::Formula(f) => f.eval(values),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formulas_follow_the_documented_syntax() {
        let f = Formula::parse("-4.0e5 * exp(-((x - 0.5)^2) / 0.01) + 1/2 + sqrt(y) * sin(pi / 2)")
            .unwrap();
        let v = f.eval(&[("x", 0.5), ("y", 4.0)]);
        assert!((v - (-4.0e5 + 0.5 + 2.0)).abs() < 1e-9, "{v}");
        assert!(f.check_variables(&["x", "y"]).is_ok());
        let err = f.check_variables(&["t"]).unwrap_err();
        assert!(err.contains("unknown variable `x`"), "{err}");
        assert!(Formula::parse("sin(x").is_err());
        let cos = Formula::parse("1e-3 * cos(2 * pi * 500 * t)").unwrap();
        assert!((cos.eval(&[("t", 1e-3)]) + 1e-3).abs() < 1e-15);
    }
}
