//! Key paths into a scenario document, as its errors print them (`network.delay.value`,
//! `agents[2].mass`, `controller.collision_free_formation.max_force`), plus `agents[*].KEY`
//! for every element of an array: a campaign or a sweep sets the value found there.

use toml::Value;

/// One step of a key path.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    /// a table key
    Key(String),
    /// an array element
    Index(usize),
    /// every element of an array
    Every,
}

/// Parses `path` (`a.b[2].c`, `agents[*].mass`) into its steps.
fn steps(path: &str) -> Result<Vec<Step>, String> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() {
            return Err(format!("`{path}`: empty key before `{part}`"));
        }
        out.push(Step::Key(name.to_string()));
        while let Some(inner) = rest.strip_prefix('[') {
            let close = inner.find(']').ok_or_else(|| format!("`{path}`: `[` without `]`"))?;
            let index = &inner[..close];
            out.push(match index {
                "*" => Step::Every,
                _ => Step::Index(index.parse().map_err(|_| format!("`{path}`: `[{index}]` is not an index or `*`"))?),
            });
            rest = &inner[close + 1..];
        }
        if !rest.is_empty() {
            return Err(format!("`{path}`: unexpected `{rest}`"));
        }
    }
    if out.is_empty() {
        return Err("empty key path".into());
    }
    Ok(out)
}

/// `new` converted to the kind of number already at the place it replaces (an integral float
/// where an integer was, an integer where a float was), so `seed = 3` stays an integer.
fn like(old: Option<&Value>, new: &Value) -> Value {
    match (old, new) {
        (Some(Value::Integer(_)), Value::Float(f)) if f.fract() == 0.0 && f.abs() < 9.0e15 => Value::Integer(*f as i64),
        (Some(Value::Float(_)), Value::Integer(i)) => Value::Float(*i as f64),
        _ => new.clone(),
    }
}

/// Sets `value` at `path` in `doc`, creating missing tables on the way (the scenario's
/// checks then refuse a key the schema does not have); every `[*]` element gets it.
pub fn set(doc: &mut Value, path: &str, value: &Value) -> Result<(), String> {
    let steps = steps(path)?;
    set_steps(doc, &steps, value, path)
}

fn set_steps(at: &mut Value, steps: &[Step], value: &Value, path: &str) -> Result<(), String> {
    let Some((first, rest)) = steps.split_first() else { return Ok(()) };
    match first {
        Step::Key(k) => {
            let table = at.as_table_mut().ok_or_else(|| format!("`{path}`: `{k}` is not inside a table"))?;
            if rest.is_empty() {
                let new = like(table.get(k), value);
                table.insert(k.clone(), new);
                return Ok(());
            }
            let next = table.entry(k.clone()).or_insert_with(|| Value::Table(toml::Table::new()));
            set_steps(next, rest, value, path)
        }
        Step::Index(i) => {
            let array = at.as_array_mut().ok_or_else(|| format!("`{path}`: `[{i}]` indexes something not an array"))?;
            let len = array.len();
            let element = array.get_mut(*i).ok_or_else(|| format!("`{path}`: index {i} beyond the {len} elements"))?;
            if rest.is_empty() {
                *element = like(Some(element), value);
                return Ok(());
            }
            set_steps(element, rest, value, path)
        }
        Step::Every => {
            let array =
                at.as_array_mut().ok_or_else(|| format!("`{path}`: `[*]` applies to something not an array"))?;
            for element in array.iter_mut() {
                if rest.is_empty() {
                    *element = like(Some(element), value);
                } else {
                    set_steps(element, rest, value, path)?;
                }
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Value {
        toml::from_str("seed = 1\n[net]\nloss = 0.0\n[[agents]]\nmass = 1.0\n[[agents]]\nmass = 2.0\n").expect("toml")
    }

    #[test]
    fn sets_keys_indices_and_every_element() {
        let mut d = doc();
        set(&mut d, "net.loss", &Value::Float(0.25)).expect("set");
        set(&mut d, "agents[1].mass", &Value::Float(5.0)).expect("set");
        assert_eq!(d["net"]["loss"].as_float(), Some(0.25));
        assert_eq!(d["agents"][0]["mass"].as_float(), Some(1.0));
        assert_eq!(d["agents"][1]["mass"].as_float(), Some(5.0));
        set(&mut d, "agents[*].mass", &Value::Integer(7)).expect("set");
        assert_eq!(d["agents"][0]["mass"].as_float(), Some(7.0), "a float stays a float");
        set(&mut d, "seed", &Value::Float(4.0)).expect("set");
        assert_eq!(d["seed"].as_integer(), Some(4), "an integer stays an integer");
        set(&mut d, "net.delay.value", &Value::Float(0.1)).expect("missing tables are created");
        assert_eq!(d["net"]["delay"]["value"].as_float(), Some(0.1));
    }

    #[test]
    fn bad_paths_are_named() {
        let mut d = doc();
        assert!(set(&mut d, "agents[5].mass", &Value::Float(1.0)).unwrap_err().contains("index 5 beyond the 2"));
        assert!(set(&mut d, "agents[x].mass", &Value::Float(1.0)).unwrap_err().contains("not an index"));
        assert!(set(&mut d, "seed.value", &Value::Float(1.0)).unwrap_err().contains("not inside a table"));
        assert!(set(&mut d, "net..loss", &Value::Float(1.0)).unwrap_err().contains("empty key"));
    }
}
