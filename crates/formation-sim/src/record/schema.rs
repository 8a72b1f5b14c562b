//! Building blocks of the JSON Schemas written into the recording.
//!
//! Foxglove derives a topic's field list from its schema with a small parser that accepts,
//! under `properties`, only a single `type` of `boolean`, `string`, `number`, `integer`,
//! `object` or `array` (whose `items` must again be one of these, never an array), or a
//! `oneOf` of numeric constants. A nullable type (`["number", "null"]`) or an array of arrays
//! makes it reject the whole topic. Fields of that kind (the `(N, 3)` rows with `null` for
//! non-finite values) are therefore declared under `patternProperties` with an exact
//! `^name$` pattern: a JSON Schema validator checks them as strictly as under `properties`,
//! while Foxglove's parser, which reads `properties` only, skips them and still shows them
//! in its raw message view.

use serde_json::{Map, Value, json};

/// A `number` field.
pub(crate) fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

/// A non-negative `integer` field.
pub(crate) fn integer(description: &str) -> Value {
    json!({ "type": "integer", "minimum": 0, "description": description })
}

/// A `boolean` field.
pub(crate) fn boolean(description: &str) -> Value {
    json!({ "type": "boolean", "description": description })
}

/// A `string` field.
pub(crate) fn string(description: &str) -> Value {
    json!({ "type": "string", "description": description })
}

/// An array of `items`.
pub(crate) fn array(items: Value, description: &str) -> Value {
    json!({ "type": "array", "items": items, "description": description })
}

/// An array of exactly `len` elements of `items`.
pub(crate) fn array_of_len(items: Value, len: usize, description: &str) -> Value {
    json!({
        "type": "array",
        "items": items,
        "minItems": len,
        "maxItems": len,
        "description": description,
    })
}

/// `len` rows of `[x, y, z]`, each number `null` where it was not finite.
pub(crate) fn vec3_rows(len: usize, description: &str) -> Value {
    array_of_len(nullable_vec3(), len, description)
}

/// `len` rows, each `[x, y, z]` (numbers `null` where not finite) or `null` as a whole.
pub(crate) fn optional_vec3_rows(len: usize, description: &str) -> Value {
    let row = json!({
        "type": ["array", "null"],
        "items": { "type": ["number", "null"] },
        "minItems": 3,
        "maxItems": 3,
    });
    array_of_len(row, len, description)
}

/// One `[x, y, z]`, each number `null` where it was not finite.
pub(crate) fn vec3(description: &str) -> Value {
    let mut v = nullable_vec3();
    v["description"] = description.into();
    v
}

/// `[x, y, z]` with each number `null` where it was not finite.
fn nullable_vec3() -> Value {
    json!({
        "type": "array",
        "items": { "type": ["number", "null"] },
        "minItems": 3,
        "maxItems": 3,
    })
}

/// An object schema: every field in `properties` is required; the fields in `hidden` are
/// also required but declared under `patternProperties` (see the module docs);
/// no other key is allowed.
pub(crate) fn object(
    title: &str,
    description: &str,
    properties: Vec<(&str, Value)>,
    hidden: Vec<(&str, Value)>,
) -> Value {
    let required: Vec<&str> = properties.iter().chain(hidden.iter()).map(|(name, _)| *name).collect();
    object_with_optional(title, description, properties, hidden, required)
}

/// Like [`object`], but only the fields named in `required` must be present.
pub(crate) fn object_with_optional(
    title: &str,
    description: &str,
    properties: Vec<(&str, Value)>,
    hidden: Vec<(&str, Value)>,
    required: Vec<&str>,
) -> Value {
    let mut schema = Map::new();
    schema.insert("title".into(), title.into());
    schema.insert("description".into(), description.into());
    schema.insert("type".into(), "object".into());
    let props: Map<String, Value> = properties.into_iter().map(|(name, s)| (name.to_string(), s)).collect();
    schema.insert("properties".into(), Value::Object(props));
    if !hidden.is_empty() {
        let patterns: Map<String, Value> = hidden.into_iter().map(|(name, s)| (format!("^{name}$"), s)).collect();
        schema.insert("patternProperties".into(), Value::Object(patterns));
    }
    schema.insert("additionalProperties".into(), false.into());
    schema.insert("required".into(), required.into());
    Value::Object(schema)
}

/// The schema as the text stored in the MCAP schema record.
pub(crate) fn to_text(schema: &Value) -> Vec<u8> {
    // Serialising a `Value` cannot fail: its keys are strings.
    serde_json::to_vec_pretty(schema).unwrap_or_default()
}

/// Test-only checks of schemas and of messages against them.
#[cfg(test)]
pub(crate) mod check {
    use serde_json::Value;

    /// Mirrors Foxglove's `parseJsonSchema`: `Err` names the field it would reject.
    pub(crate) fn foxglove_parsable(schema: &Value) -> Result<(), String> {
        fields(schema, "")
    }

    fn fields(schema: &Value, at: &str) -> Result<(), String> {
        if schema["type"] != "object" {
            return Err(format!("{at}: expected \"type\": \"object\""));
        }
        let props = schema["properties"].as_object().ok_or_else(|| format!("{at}: an object needs `properties`"))?;
        for (name, field) in props {
            let path = format!("{at}.{name}");
            if let Some(alternatives) = field["oneOf"].as_array() {
                if alternatives.iter().all(|a| a["const"].is_number()) {
                    continue;
                }
                return Err(format!("{path}: oneOf alternatives must be numbers"));
            }
            match field["type"].as_str() {
                Some("boolean" | "number" | "integer") => {}
                Some("string") => match field.get("contentEncoding") {
                    None => {}
                    Some(e) if e == "base64" => {}
                    Some(e) => return Err(format!("{path}: contentEncoding {e}")),
                },
                Some("object") => fields(field, &path)?,
                Some("array") => match field["items"]["type"].as_str() {
                    Some("boolean" | "number" | "integer") => {}
                    Some("string") if field["items"].get("contentEncoding").is_none() => {}
                    Some("object") => fields(&field["items"], &path)?,
                    other => return Err(format!("{path}: array items of type {other:?}")),
                },
                other => return Err(format!("{path}: type {other:?}")),
            }
        }
        Ok(())
    }

    /// Checks `value` against `schema` for the keywords these schemas use (`type`,
    /// `properties`, exact `^name$` `patternProperties`, `required`, `items`, `minItems`,
    /// `maxItems`, `minimum`, `maximum`, `oneOf` of constants). Stricter than JSON Schema:
    /// an object key declared nowhere is an error even without `additionalProperties`.
    pub(crate) fn validate(value: &Value, schema: &Value, at: &str) -> Result<(), String> {
        if let Some(alternatives) = schema["oneOf"].as_array() {
            return if alternatives.iter().any(|a| &a["const"] == value) {
                Ok(())
            } else {
                Err(format!("{at}: {value} matches no oneOf constant"))
            };
        }
        let types: Vec<&str> = match &schema["type"] {
            Value::String(t) => vec![t.as_str()],
            Value::Array(ts) => ts.iter().filter_map(Value::as_str).collect(),
            other => return Err(format!("{at}: schema without a type ({other})")),
        };
        let matches = |t: &str| match t {
            "null" => value.is_null(),
            "boolean" => value.is_boolean(),
            "string" => value.is_string(),
            "number" => value.is_number(),
            "integer" => value.is_u64() || value.is_i64(),
            "array" => value.is_array(),
            "object" => value.is_object(),
            _ => false,
        };
        if !types.iter().any(|t| matches(t)) {
            return Err(format!("{at}: {value} is not of type {types:?}"));
        }
        if let (Some(x), Some(min)) = (value.as_f64(), schema["minimum"].as_f64())
            && x < min
        {
            return Err(format!("{at}: {x} < minimum {min}"));
        }
        if let (Some(x), Some(max)) = (value.as_f64(), schema["maximum"].as_f64())
            && x > max
        {
            return Err(format!("{at}: {x} > maximum {max}"));
        }
        if let Some(items) = value.as_array() {
            let len = items.len() as u64;
            if schema["minItems"].as_u64().is_some_and(|min| len < min)
                || schema["maxItems"].as_u64().is_some_and(|max| len > max)
            {
                return Err(format!("{at}: {len} items out of the allowed range"));
            }
            for (i, item) in items.iter().enumerate() {
                validate(item, &schema["items"], &format!("{at}[{i}]"))?;
            }
        }
        if let Some(object) = value.as_object() {
            for name in schema["required"].as_array().into_iter().flatten() {
                let name = name.as_str().unwrap_or_default();
                if !object.contains_key(name) {
                    return Err(format!("{at}: missing required `{name}`"));
                }
            }
            for (name, field) in object {
                let path = format!("{at}.{name}");
                let declared =
                    schema["properties"].get(name).or_else(|| schema["patternProperties"].get(format!("^{name}$")));
                match declared {
                    Some(field_schema) => validate(field, field_schema, &path)?,
                    None => return Err(format!("{path}: not declared in the schema")),
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::check::{foxglove_parsable, validate};
    use super::*;

    #[test]
    fn hidden_fields_are_validated_but_invisible_to_foxglove() {
        let schema = object(
            "t.T",
            "test",
            vec![("time", number("t"))],
            vec![("rows", vec3_rows(2, "rows")), ("maybe", optional_vec3_rows(2, "m"))],
        );
        assert_eq!(foxglove_parsable(&schema), Ok(()));
        let ok = json!({"time": 1.0, "rows": [[1, 2, 3], [null, 0, 0]], "maybe": [null, [1, 2, 3]]});
        assert_eq!(validate(&ok, &schema, ""), Ok(()));
        let short = json!({"time": 1.0, "rows": [[1, 2]], "maybe": [null, null]});
        assert!(validate(&short, &schema, "").is_err());
        let missing = json!({"time": 1.0, "maybe": [null, null]});
        assert!(validate(&missing, &schema, "").is_err());
        let extra = json!({"time": 1.0, "rows": [[1, 2, 3], [1, 2, 3]], "maybe": [null, null], "x": 1});
        assert!(validate(&extra, &schema, "").is_err());
    }

    #[test]
    fn foxglove_rejects_nullable_and_nested_arrays_under_properties() {
        let nullable = object("t.T", "", vec![("x", json!({"type": ["number", "null"]}))], vec![]);
        assert!(foxglove_parsable(&nullable).is_err());
        let nested = object("t.T", "", vec![("rows", vec3_rows(1, ""))], vec![]);
        assert!(foxglove_parsable(&nested).is_err());
    }
}
