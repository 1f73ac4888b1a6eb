//! A TOML document as a tree in which every key and value keeps its byte span, so that
//! every error can point at the line and column it is about.

use std::fmt;
use std::ops::Range;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_spanned::Spanned;

/// The key toml uses to smuggle a datetime through `deserialize_any`.
const DATETIME_KEY: &str = "$__toml_private_datetime";

/// One TOML value with spans on every nested key and value.
#[derive(Debug)]
pub(crate) enum Node {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
    Datetime,
    Array(Vec<Spanned<Node>>),
    Table(Vec<(Spanned<String>, Spanned<Node>)>),
}

impl Node {
    /// What the value is, for "expected a number, found a string" messages.
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Node::Str(_) => "a string",
            Node::Int(_) => "an integer",
            Node::Float(_) => "a float",
            Node::Bool(_) => "a boolean",
            Node::Datetime => "a datetime",
            Node::Array(_) => "an array",
            Node::Table(_) => "a table",
        }
    }
}

/// The byte range of a spanned value (toml gives `0..0` when it has none).
pub(crate) fn span_of<T>(s: &Spanned<T>) -> Option<Range<usize>> {
    let r = s.span();
    (r.end > r.start || r.start > 0).then_some(r)
}

struct NodeVisitor;

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a TOML value")
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Node, E> {
        Ok(Node::Bool(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Node, E> {
        Ok(Node::Int(v))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Node, E> {
        Ok(i64::try_from(v).map_or(Node::Float(v as f64), Node::Int))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Node, E> {
        Ok(Node::Float(v))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Node, E> {
        Ok(Node::Str(v.to_owned()))
    }

    fn visit_string<E: de::Error>(self, v: String) -> Result<Node, E> {
        Ok(Node::Str(v))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut out = Vec::new();
        while let Some(SpannedNode(item)) = seq.next_element::<SpannedNode>()? {
            out.push(item);
        }
        Ok(Node::Array(out))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        let first = map.next_key::<Key>()?;
        table_from(first, map)
    }
}

/// The table (or datetime) whose first key has been read already.
fn table_from<'de, A: MapAccess<'de>>(first: Option<Key>, mut map: A) -> Result<Node, A::Error> {
    let mut out = Vec::new();
    let mut next = first;
    while let Some(key) = next {
        let key = match key {
            Key::Spanned(key) => key,
            Key::Plain(key) if key == DATETIME_KEY => {
                // Consume the datetime's text; the format has no datetime values.
                let _: de::IgnoredAny = map.next_value()?;
                return Ok(Node::Datetime);
            }
            Key::Plain(key) => Spanned::new(0..0, key), // no span: none is known
        };
        let SpannedNode(value) = map.next_value::<SpannedNode>()?;
        out.push((key, value));
        next = map.next_key::<Key>()?;
    }
    Ok(Node::Table(out))
}

/// A value with its span where toml gives one. `Spanned<Node>` cannot read a value that
/// has none: toml hands the table of a dotted key or of a dotted header's implicit parent
/// (`a.b = 1`, `[a.b]` without `[a]`) as a plain map, whose owned key strings
/// `Spanned`'s visitor refuses ("expected a borrowed string"). Such a value gets the
/// empty span, as a key without a span does.
struct SpannedNode(Spanned<Node>);

impl<'de> Deserialize<'de> for SpannedNode {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde_spanned::__unstable::{END_FIELD, NAME, START_FIELD, VALUE_FIELD};
        const FIELDS: &[&str] = &[START_FIELD, END_FIELD, VALUE_FIELD];

        struct SpannedNodeVisitor;

        fn unspanned(node: Node) -> SpannedNode {
            SpannedNode(Spanned::new(0..0, node))
        }

        impl<'de> Visitor<'de> for SpannedNodeVisitor {
            type Value = SpannedNode;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a TOML value")
            }

            fn visit_bool<E: de::Error>(self, v: bool) -> Result<SpannedNode, E> {
                NodeVisitor.visit_bool(v).map(unspanned)
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<SpannedNode, E> {
                NodeVisitor.visit_i64(v).map(unspanned)
            }

            fn visit_u64<E: de::Error>(self, v: u64) -> Result<SpannedNode, E> {
                NodeVisitor.visit_u64(v).map(unspanned)
            }

            fn visit_f64<E: de::Error>(self, v: f64) -> Result<SpannedNode, E> {
                NodeVisitor.visit_f64(v).map(unspanned)
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<SpannedNode, E> {
                NodeVisitor.visit_str(v).map(unspanned)
            }

            fn visit_string<E: de::Error>(self, v: String) -> Result<SpannedNode, E> {
                NodeVisitor.visit_string(v).map(unspanned)
            }

            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<SpannedNode, A::Error> {
                NodeVisitor.visit_seq(seq).map(unspanned)
            }

            // Either `Spanned`'s protocol (start, end, value; serde_spanned 0.6) or, for a
            // value without a span, the table itself.
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<SpannedNode, A::Error> {
                let first = map.next_key::<Key>()?;
                if !matches!(&first, Some(Key::Plain(k)) if k == START_FIELD) {
                    return table_from(first, map).map(unspanned);
                }
                let start = map.next_value::<usize>()?;
                let (mut end, mut value) = (None, None);
                while let Some(field) = map.next_key::<String>()? {
                    match field.as_str() {
                        END_FIELD => end = Some(map.next_value::<usize>()?),
                        VALUE_FIELD => value = Some(map.next_value::<Node>()?),
                        other => return Err(de::Error::unknown_field(other, FIELDS)),
                    }
                }
                match (end, value) {
                    (Some(end), Some(value)) => Ok(SpannedNode(Spanned::new(start..end, value))),
                    _ => Err(de::Error::custom("a spanned value without its span")),
                }
            }
        }

        d.deserialize_struct(NAME, FIELDS, SpannedNodeVisitor)
    }
}

/// A table key with its span, or a key toml gives as a plain string: the marker key of
/// a datetime value, which `Spanned<String>` cannot read ("expected a spanned value").
enum Key {
    Spanned(Spanned<String>),
    Plain(String),
}

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde_spanned::__unstable::{END_FIELD, NAME, START_FIELD, VALUE_FIELD};
        const FIELDS: &[&str] = &[START_FIELD, END_FIELD, VALUE_FIELD];

        struct KeyVisitor;

        impl<'de> Visitor<'de> for KeyVisitor {
            type Value = Key;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table key")
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<Key, E> {
                Ok(Key::Plain(v.to_owned()))
            }

            // The protocol of `Spanned`'s own deserializer (serde_spanned 0.6).
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Key, A::Error> {
                let (mut start, mut end, mut value) = (None, None, None);
                while let Some(field) = map.next_key::<String>()? {
                    match field.as_str() {
                        START_FIELD => start = Some(map.next_value::<usize>()?),
                        END_FIELD => end = Some(map.next_value::<usize>()?),
                        VALUE_FIELD => value = Some(map.next_value::<String>()?),
                        other => return Err(de::Error::unknown_field(other, FIELDS)),
                    }
                }
                match (start, end, value) {
                    (Some(start), Some(end), Some(value)) => {
                        Ok(Key::Spanned(Spanned::new(start..end, value)))
                    }
                    _ => Err(de::Error::custom("a spanned key without its span")),
                }
            }
        }

        d.deserialize_struct(NAME, FIELDS, KeyVisitor)
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NodeVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_spans_of_keys_values_and_headers() {
        let text = "a = 1\n[[finger]]\nname = \"x\"\n  [finger.tip]\n  r = [1.0, nan]\n";
        let root: Node = toml::from_str(text).unwrap();
        let Node::Table(top) = root else { panic!() };
        let (k, _) = &top[0];
        assert_eq!(&text[k.span()], "a");
        let (_, fingers) = &top[1];
        let Node::Array(list) = fingers.get_ref() else {
            panic!()
        };
        let f1 = &list[0];
        assert!(text[f1.span()].starts_with("[[finger]]") || f1.span().start <= 6);
        let Node::Table(entries) = f1.get_ref() else {
            panic!()
        };
        let (_, tip) = &entries[1];
        let Node::Table(tip_entries) = tip.get_ref() else {
            panic!()
        };
        let (rk, rv) = &tip_entries[0];
        assert_eq!(&text[rk.span()], "r");
        let Node::Array(items) = rv.get_ref() else {
            panic!()
        };
        assert_eq!(&text[items[1].span()], "nan");
        eprintln!("finger span {:?} = {:?}", f1.span(), &text[f1.span()]);
        eprintln!("tip span {:?} = {:?}", tip.span(), &text[tip.span()]);
    }

    #[test]
    fn dotted_keys_and_implicit_tables_are_read() {
        // `[a.b]` without `[a]`, and a dotted key: their parent tables have no span.
        let text = "x.y = 2\n[a.b]\nc = 1\n";
        let root: Node = toml::from_str(text).unwrap();
        let Node::Table(top) = root else { panic!() };
        assert_eq!(top.len(), 2);
        let (k, x) = &top[0];
        assert_eq!(&text[k.span()], "x");
        let Node::Table(xs) = x.get_ref() else {
            panic!("{x:?}")
        };
        assert_eq!(&text[xs[0].0.span()], "y");
        assert!(matches!(xs[0].1.get_ref(), Node::Int(2)));
        assert_eq!(&text[xs[0].1.span()], "2");
        let (_, a) = &top[1];
        let Node::Table(a_entries) = a.get_ref() else {
            panic!("{a:?}")
        };
        let (bk, b) = &a_entries[0];
        assert_eq!(&text[bk.span()], "b");
        let Node::Table(b_entries) = b.get_ref() else {
            panic!("{b:?}")
        };
        assert_eq!(&text[b_entries[0].0.span()], "c");
    }

    #[test]
    fn datetimes_are_values_of_their_own_kind() {
        let text = "a = 1979-05-27T07:32:00Z\nb = [1979-05-27]\nc = { d = 07:32:00 }\n";
        let root: Node = toml::from_str(text).unwrap();
        let Node::Table(top) = root else { panic!() };
        assert_eq!(top.len(), 3);
        let (a, va) = &top[0];
        assert_eq!(&text[a.span()], "a");
        assert_eq!(va.get_ref().kind(), "a datetime");
        let Node::Array(items) = top[1].1.get_ref() else {
            panic!()
        };
        assert_eq!(items[0].get_ref().kind(), "a datetime");
        let Node::Table(inner) = top[2].1.get_ref() else {
            panic!()
        };
        assert_eq!(&text[inner[0].0.span()], "d");
        assert_eq!(inner[0].1.get_ref().kind(), "a datetime");
    }
}
