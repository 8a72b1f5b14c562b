//! One varied key of a campaign and its values: `KEY=START:STOP:COUNT` (inclusive, evenly
//! spaced) or `KEY=a,b,c` (each a TOML number, boolean or bare string).

use toml::Value;

/// The most values one axis may take (a typo in COUNT should not launch a million runs).
pub const MAX_AXIS_VALUES: usize = 10_000;

/// A varied key and the values it takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// the key path (see `key_path`)
    pub key: String,
    /// its values, in order
    pub values: Vec<Value>,
}

/// One list item as a TOML value: an integer, a float, a boolean, else a string.
fn item(text: &str) -> Value {
    let t = text.trim();
    if let Ok(i) = t.parse::<i64>() {
        return Value::Integer(i);
    }
    if let Ok(f) = t.parse::<f64>() {
        return Value::Float(f);
    }
    match t {
        "true" => Value::Boolean(true),
        "false" => Value::Boolean(false),
        _ => Value::String(t.trim_matches('"').to_string()),
    }
}

/// `START:STOP:COUNT` as its `COUNT` evenly spaced values, both ends included.
fn range(key: &str, text: &str) -> Result<Vec<Value>, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [start, stop, count] = parts[..] else {
        return Err(format!("`{key}`: `{text}` is not START:STOP:COUNT"));
    };
    let number = |p: &str| p.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let (Some(a), Some(b)) = (number(start), number(stop)) else {
        return Err(format!("`{key}`: START and STOP of `{text}` must be finite numbers"));
    };
    let n: usize = count.trim().parse().map_err(|_| format!("`{key}`: COUNT of `{text}` must be a whole number"))?;
    if n == 0 || n > MAX_AXIS_VALUES {
        return Err(format!("`{key}`: COUNT of `{text}` must lie in 1..={MAX_AXIS_VALUES}"));
    }
    if n == 1 && a != b {
        return Err(format!("`{key}`: one value from {a} to {b}: give COUNT >= 2 or START = STOP"));
    }
    let step = if n > 1 { (b - a) / (n - 1) as f64 } else { 0.0 };
    Ok((0..n).map(|k| Value::Float(if k + 1 == n { b } else { a + k as f64 * step })).collect())
}

impl Axis {
    /// Parses `KEY=VALUES` (the `--vary` argument).
    pub fn parse(text: &str) -> Result<Self, String> {
        let (key, values) = text.split_once('=').ok_or_else(|| format!("`{text}`: expected KEY=VALUES"))?;
        Self::of(key.trim(), values.trim())
    }

    /// The axis of `key` over `values` (`START:STOP:COUNT` or a comma list).
    pub fn of(key: &str, values: &str) -> Result<Self, String> {
        if key.is_empty() {
            return Err(format!("`{key}={values}`: empty key"));
        }
        let values = if values.contains(':') {
            range(key, values)?
        } else {
            let items: Vec<Value> = values.split(',').filter(|v| !v.trim().is_empty()).map(item).collect();
            if items.is_empty() {
                return Err(format!("`{key}`: no values"));
            }
            if items.len() > MAX_AXIS_VALUES {
                return Err(format!("`{key}`: more than {MAX_AXIS_VALUES} values"));
            }
            items
        };
        Ok(Self { key: key.to_string(), values })
    }
}

/// A value as a CSV cell or a table label.
pub fn show(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Float(f) => format!("{f}"),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_both_ends() {
        let a = Axis::parse("network.loss_probability=0:0.5:6").expect("axis");
        assert_eq!(a.key, "network.loss_probability");
        let v: Vec<f64> = a.values.iter().map(|v| v.as_float().expect("float")).collect();
        assert_eq!(v.len(), 6);
        assert_eq!((v[0], v[5]), (0.0, 0.5));
        assert!((v[1] - 0.1).abs() < 1e-15);
    }

    #[test]
    fn lists_keep_their_kinds() {
        let a = Axis::parse("x=1, 2.5, true, cbf").expect("axis");
        assert_eq!(
            a.values,
            vec![Value::Integer(1), Value::Float(2.5), Value::Boolean(true), Value::String("cbf".into())]
        );
    }

    #[test]
    fn bad_values_are_refused_with_the_key() {
        for bad in ["k=0:1", "k=0:1:0", "k=a:1:3", "k=0:1:1", "k=", "=1,2", "k=0:nan:3", "k=0:1:99999999"] {
            assert!(Axis::parse(bad).is_err(), "{bad} was accepted");
        }
        assert!(Axis::parse("k=0:1:0").unwrap_err().contains("`k`"));
    }
}
