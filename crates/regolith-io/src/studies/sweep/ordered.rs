//! A TOML document read in document order. `toml::Table` sorts its keys; a sweep's `[vary]`
//! keys keep the order the user wrote them in (the first varies slowest, and `summary.csv`
//! lists them in that order), so the tables are read through serde's map visitor, which the
//! TOML deserializer feeds in document order.

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;
use toml::Value;

/// A table entry: a sub-table (in order) or any other value.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// A table, its entries in document order.
    Table(Vec<(String, Node)>),
    /// Anything else (arrays keep `toml::Value`s).
    Leaf(Value),
}

/// The top-level table of a document, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Document(pub Vec<(String, Node)>);

impl Document {
    /// The entry under `key`.
    pub fn get(&self, key: &str) -> Option<&Node> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
}

/// The leaves of a table as (dotted path, value), in document order. A quoted key with dots
/// (`"wheel.lug_length"`) and a dotted key (`wheel.lug_length`) give the same path.
pub fn flatten(entries: &[(String, Node)]) -> Vec<(String, Value)> {
    let mut out = Vec::new();
    fn walk(prefix: &str, entries: &[(String, Node)], out: &mut Vec<(String, Value)>) {
        for (k, v) in entries {
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                Node::Table(t) => walk(&path, t, out),
                Node::Leaf(v) => out.push((path, v.clone())),
            }
        }
    }
    walk("", entries, &mut out);
    out
}

struct NodeVisitor;

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a TOML value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Node, E> {
        Ok(Node::Leaf(Value::Boolean(v)))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Node, E> {
        Ok(Node::Leaf(Value::Integer(v)))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Node, E> {
        i64::try_from(v)
            .map(|v| Node::Leaf(Value::Integer(v)))
            .map_err(|_| E::custom("integer out of range"))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Node, E> {
        Ok(Node::Leaf(Value::Float(v)))
    }
    fn visit_str<E>(self, v: &str) -> Result<Node, E> {
        Ok(Node::Leaf(Value::String(v.to_string())))
    }
    fn visit_string<E>(self, v: String) -> Result<Node, E> {
        Ok(Node::Leaf(Value::String(v)))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element::<Value>()? {
            items.push(v);
        }
        Ok(Node::Leaf(Value::Array(items)))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        let mut entries = Vec::new();
        while let Some((k, v)) = map.next_entry::<String, Node>()? {
            entries.push((k, v));
        }
        Ok(Node::Table(entries))
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Node, D::Error> {
        d.deserialize_any(NodeVisitor)
    }
}

impl<'de> Deserialize<'de> for Document {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Document, D::Error> {
        match d.deserialize_map(NodeVisitor)? {
            Node::Table(t) => Ok(Document(t)),
            Node::Leaf(_) => Err(serde::de::Error::custom("expected a table")),
        }
    }
}
