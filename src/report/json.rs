//! Writing JSON documents from typed values, with the bytes `serde_json::Value` gave.
//!
//! The documents used to be `Value` trees (serde_json with `preserve_order`): an object's keys
//! in insertion order, a key inserted twice keeping its first place and its last value, f64 in
//! serde_json's shortest round-trip form, NaN and ±∞ as `null`. The typed documents are written
//! straight from the results instead (no tree: ~3,000 numbers a frame would each be a heap
//! node), and reproduce exactly that: serde_json's serializer writes a non-finite f64 as `null`
//! and a finite one with the same float formatter (zmij in serde_json 1.0.157, ryu before) as
//! it writes a `Value::Number`; what is left to keep is the object semantics, which [`KeyPlan`]
//! gives objects keyed by names (coordinates, contributors, bodies, …).

use std::collections::HashMap;
use std::io::Write;

use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};

/// Which entries of a list of keys an object writes, and in which order: each distinct key once,
/// where it first occurs, with the value of its last occurrence — what inserting the entries
/// one by one into a `serde_json::Map` keeps. With distinct keys (the usual case) it is every
/// entry in order.
#[derive(Debug, Clone, Default)]
pub struct KeyPlan {
    /// Indices into the key list of the entries written, in the order written.
    slots: Vec<usize>,
}

impl KeyPlan {
    pub fn new<'a>(keys: impl IntoIterator<Item = &'a str>) -> Self {
        let keys: Vec<&str> = keys.into_iter().collect();
        let mut slots: Vec<usize> = Vec::with_capacity(keys.len());
        if keys.len() <= 16 {
            // Small objects (a frame's feet, a knee's entries): a scan is cheaper than a hash.
            for (i, k) in keys.iter().enumerate() {
                match slots.iter().position(|&s| keys[s] == *k) {
                    Some(p) => slots[p] = i,
                    None => slots.push(i),
                }
            }
        } else {
            let mut at: HashMap<&str, usize> = HashMap::with_capacity(keys.len());
            for (i, k) in keys.iter().enumerate() {
                match at.get(k) {
                    Some(&p) => slots[p] = i,
                    None => {
                        at.insert(k, slots.len());
                        slots.push(i);
                    }
                }
            }
        }
        KeyPlan { slots }
    }

    /// The entries written: indices into the key list.
    pub fn slots(&self) -> &[usize] {
        &self.slots
    }

    pub fn len(&self) -> usize {
        self.slots.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }
}

/// An object whose `i`-th entry is `key(i): value(i)`, written by `plan`.
pub struct Entries<'p, K, V> {
    pub plan: &'p KeyPlan,
    pub key: K,
    pub value: V,
}

impl<'p, K, V, KS, VS> Serialize for Entries<'p, K, V>
where
    K: Fn(usize) -> KS,
    V: Fn(usize) -> VS,
    KS: Serialize,
    VS: Serialize,
{
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.plan.len()))?;
        for &i in self.plan.slots() {
            m.serialize_entry(&(self.key)(i), &(self.value)(i))?;
        }
        m.end()
    }
}

/// An object of (key, value) pairs whose keys may repeat (written by a [`KeyPlan`] of them).
pub struct Pairs<'a, K, V>(pub &'a [(K, V)]);

impl<K: AsRef<str>, V: Serialize> Serialize for Pairs<'_, K, V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let plan = KeyPlan::new(self.0.iter().map(|(k, _)| k.as_ref()));
        Entries {
            plan: &plan,
            key: |i: usize| self.0[i].0.as_ref(),
            value: |i: usize| &self.0[i].1,
        }
        .serialize(s)
    }
}

/// An array whose `i`-th element is `item(i)`, for `i` in `0..len`.
pub struct Seq<F> {
    pub len: usize,
    pub item: F,
}

impl<F, T> Serialize for Seq<F>
where
    F: Fn(usize) -> T,
    T: Serialize,
{
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut q = s.serialize_seq(Some(self.len))?;
        for i in 0..self.len {
            q.serialize_element(&(self.item)(i))?;
        }
        q.end()
    }
}

/// How a document is laid out on the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// serde_json's pretty printer (two-space indent), as the documents have always been
    /// written to a terminal.
    Pretty,
    /// No whitespace at all: the same document, about a third of the bytes for the frame
    /// series, for files and pipes.
    Compact,
}

/// A comma, a newline and indentation: what precedes every value of a pretty document.
const BREAK: &[u8; 2 + 2 * 128] = &{
    let mut b = [b' '; 2 + 2 * 128];
    b[0] = b',';
    b[1] = b'\n';
    b
};

/// serde_json's `PrettyFormatter` (two-space indent), byte for byte, with each value's line
/// break and indentation written in one call: serde_json writes the indentation one level at a
/// time, i.e. five or six writes before each number of a frame (the frame series are four or
/// five levels deep), which made the pretty document twice as slow to write as the compact one.
#[derive(Debug, Default)]
pub struct Pretty {
    level: usize,
    has_value: bool,
}

impl Pretty {
    /// `,`(unless `first`), a newline and the indentation of `level`.
    fn line_break<W: ?Sized + Write>(w: &mut W, level: usize, first: bool) -> std::io::Result<()> {
        let from = usize::from(first);
        let n = 2 * level;
        if n <= BREAK.len() - 2 {
            return w.write_all(&BREAK[from..2 + n]);
        }
        // Deeper than 128 levels (no document of ours is): the rest of the indent in pieces.
        w.write_all(&BREAK[from..])?;
        let mut left = n - (BREAK.len() - 2);
        while left > 0 {
            let k = left.min(BREAK.len() - 2);
            w.write_all(&BREAK[2..2 + k])?;
            left -= k;
        }
        Ok(())
    }

    fn close<W: ?Sized + Write>(&mut self, w: &mut W, bracket: &[u8]) -> std::io::Result<()> {
        self.level = self.level.saturating_sub(1);
        if self.has_value {
            // a newline and the indentation of the closing bracket's level (no comma)
            Self::line_break(w, self.level, true)?;
        }
        w.write_all(bracket)
    }
}

impl serde_json::ser::Formatter for Pretty {
    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.level += 1;
        self.has_value = false;
        w.write_all(b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.close(w, b"]")
    }

    fn begin_array_value<W: ?Sized + Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        Self::line_break(w, self.level, first)
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.level += 1;
        self.has_value = false;
        w.write_all(b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.close(w, b"}")
    }

    fn begin_object_key<W: ?Sized + Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        Self::line_break(w, self.level, first)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        w.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }
}

/// Writes `doc` and a final newline to `out` through a buffer (one `write` per 64 kB instead
/// of one per token: stdout is line-buffered, and a pretty document has a line per number).
pub fn write_document<T: Serialize + ?Sized, W: Write>(
    doc: &T,
    out: W,
    layout: Layout,
) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::with_capacity(1 << 16, out);
    match layout {
        Layout::Pretty => doc.serialize(&mut serde_json::Serializer::with_formatter(
            &mut w,
            Pretty::default(),
        )),
        Layout::Compact => serde_json::to_writer(&mut w, doc),
    }
    .map_err(std::io::Error::from)?;
    w.write_all(b"\n")?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{json, Map, Value};

    #[test]
    fn a_repeated_key_keeps_its_first_place_and_its_last_value_as_a_value_map_does() {
        for keys in [
            vec!["a", "b", "a", "c", "b"],
            (0..40)
                .map(|i| ["x", "y", "z", "w"][i % 4])
                .collect::<Vec<_>>(),
            vec![],
        ] {
            let mut map = Map::new();
            for (i, k) in keys.iter().enumerate() {
                map.insert(k.to_string(), json!(i));
            }
            let plan = KeyPlan::new(keys.iter().copied());
            let typed = Entries {
                plan: &plan,
                key: |i: usize| keys[i],
                value: |i: usize| i,
            };
            assert_eq!(
                serde_json::to_string_pretty(&typed).unwrap(),
                serde_json::to_string_pretty(&Value::Object(map)).unwrap()
            );
        }
    }

    #[test]
    fn the_pretty_layout_is_serde_jsons_byte_for_byte() {
        let mut deep = json!(1.5);
        for i in 0..140 {
            deep = if i % 2 == 0 {
                json!([deep, [], {}, "x"])
            } else {
                json!({"a": deep, "b": [0.1, -2, null], "c": {}})
            };
        }
        for v in [
            json!([]),
            json!({}),
            json!(0),
            json!([[], [[]], {"k": {}}]),
            deep,
        ] {
            let mut ours = Vec::new();
            write_document(&v, &mut ours, Layout::Pretty).unwrap();
            let mut theirs = serde_json::to_vec_pretty(&v).unwrap();
            theirs.push(b'\n');
            assert_eq!(
                String::from_utf8(ours).unwrap(),
                String::from_utf8(theirs).unwrap()
            );
        }
    }

    #[test]
    fn floats_are_written_as_a_value_writes_them() {
        let xs = [
            0.1,
            -0.0,
            1e-300,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            5e-324,
            123456789.0,
        ];
        let v: Vec<Value> = xs.iter().map(|x| json!(x)).collect();
        assert_eq!(
            serde_json::to_string(&xs[..]).unwrap(),
            serde_json::to_string(&v).unwrap()
        );
        let empty: [f64; 0] = [];
        assert_eq!(
            serde_json::to_string_pretty(&Seq {
                len: 0,
                item: |i: usize| empty[i]
            })
            .unwrap(),
            serde_json::to_string_pretty(&json!([])).unwrap()
        );
    }
}
