//! A preset file as a tree of its sections, for setting one field by its
//! path (`section.field`, what a sweep overrides): serde walks the file
//! types, so the tree knows every field, including those the file leaves
//! out at their defaults (`skip_serializing_if`), with no list kept by
//! hand. A leaf holds its value as RON text; the tree is written back as
//! RON and parsed and validated as any preset is, so a value set here has
//! exactly the type and range rules of its field.

use std::fmt;

use serde::ser::{self, Impossible, Serialize};

use super::PresetFile;

/// One value of a preset file.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// A struct (or the struct variant `variant`): its fields in order,
    /// `None` for a field the file leaves out at its default.
    Section {
        variant: Option<&'static str>,
        fields: Vec<(&'static str, Option<Node>)>,
    },
    /// Any other value, as its RON text.
    Leaf(String),
}

/// Why a field path cannot be set; the message names which part of the
/// path is not a field and which fields there are.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PathError {
    /// An empty part (`a..b`, a leading or trailing dot).
    NotAPath { path: String },
    /// `part` is not a field of the section `parent` (`None`: the preset);
    /// `fields` are that section's, those written out first.
    NoField {
        path: String,
        parent: Option<String>,
        part: String,
        fields: Vec<&'static str>,
    },
    /// `value` (a prefix of `path`) is a value, not a section.
    NotASection { path: String, value: String },
}

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathError::NotAPath { path } => {
                write!(f, "`{path}` is not a field path (section.field)")
            }
            PathError::NoField {
                path,
                parent,
                part,
                fields,
            } => {
                let parent = match parent {
                    None => "the preset".to_string(),
                    Some(p) => format!("`{p}`"),
                };
                write!(
                    f,
                    "`{path}`: {parent} has no field `{part}` (its fields: {})",
                    fields.join(", ")
                )
            }
            PathError::NotASection { path, value } => {
                write!(
                    f,
                    "`{path}`: `{value}` is a value, not a section with fields"
                )
            }
        }
    }
}

impl std::error::Error for PathError {}

impl Node {
    /// The tree of `file`: every field of every section, those the file
    /// would leave out as `None`.
    pub fn of(file: &PresetFile) -> Node {
        file.serialize(ToNode)
            .expect("preset file types always serialise")
    }

    /// Sets the field at `path` (`a.b.c`) to the RON text `value` (a field
    /// left out is set all the same). Nothing is checked of the value: the
    /// parse of [`Node::to_ron`]'s text does that.
    pub fn set(&mut self, path: &str, value: &str) -> Result<(), PathError> {
        let parts: Vec<&str> = path.split('.').collect();
        if parts.iter().any(|p| p.is_empty()) {
            return Err(PathError::NotAPath { path: path.into() });
        }
        let mut node = self;
        for (depth, part) in parts.iter().enumerate() {
            let Node::Section { fields, .. } = node else {
                return Err(PathError::NotASection {
                    path: path.into(),
                    value: parts[..depth].join("."),
                });
            };
            let Some(i) = fields.iter().position(|(name, _)| name == part) else {
                return Err(PathError::NoField {
                    path: path.into(),
                    parent: (depth > 0).then(|| parts[..depth].join(".")),
                    part: (*part).into(),
                    fields: field_names(fields),
                });
            };
            let slot = &mut fields[i].1;
            if depth + 1 == parts.len() {
                *slot = Some(Node::Leaf(value.trim().to_string()));
                return Ok(());
            }
            node = slot.as_mut().ok_or_else(|| PathError::NotASection {
                path: path.into(),
                value: parts[..=depth].join("."),
            })?;
        }
        unreachable!("the loop returns at the last part")
    }

    /// The tree as RON text (a field left out stays out).
    pub fn to_ron(&self) -> String {
        let mut out = String::new();
        self.write(&mut out);
        out
    }

    fn write(&self, out: &mut String) {
        match self {
            Node::Leaf(text) => out.push_str(text),
            Node::Section { variant, fields } => {
                out.push_str(variant.unwrap_or(""));
                out.push_str("(\n");
                for (name, node) in fields {
                    if let Some(node) = node {
                        out.push_str(name);
                        out.push_str(": ");
                        node.write(out);
                        out.push_str(",\n");
                    }
                }
                out.push(')');
            }
        }
    }
}

/// A section's field names: those written out, then those left out.
fn field_names(fields: &[(&'static str, Option<Node>)]) -> Vec<&'static str> {
    let written = fields.iter().filter(|(_, n)| n.is_some());
    let left_out = fields.iter().filter(|(_, n)| n.is_none());
    written.chain(left_out).map(|(name, _)| *name).collect()
}

/// The serializer that builds a [`Node`] of a struct; any other value is
/// refused with [`NotSection::Leaf`] (its field then holds its RON text).
struct ToNode;

/// Why [`ToNode`] gave no section.
#[derive(Debug)]
enum NotSection {
    /// The value is not a struct.
    Leaf,
    /// serde or ron failed.
    Custom(String),
}

impl fmt::Display for NotSection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NotSection::Leaf => f.write_str("not a struct"),
            NotSection::Custom(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for NotSection {}

impl ser::Error for NotSection {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        NotSection::Custom(msg.to_string())
    }
}

/// A section being built.
struct SectionBuilder {
    variant: Option<&'static str>,
    fields: Vec<(&'static str, Option<Node>)>,
}

impl SectionBuilder {
    fn field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NotSection> {
        let node = match value.serialize(ToNode) {
            Ok(node) => node,
            Err(NotSection::Leaf) => {
                Node::Leaf(ron::to_string(value).map_err(|e| NotSection::Custom(e.to_string()))?)
            }
            Err(e) => return Err(e),
        };
        self.fields.push((key, Some(node)));
        Ok(())
    }

    fn end(self) -> Node {
        Node::Section {
            variant: self.variant,
            fields: self.fields,
        }
    }
}

impl ser::SerializeStruct for SectionBuilder {
    type Ok = Node;
    type Error = NotSection;

    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NotSection> {
        self.field(key, value)
    }

    /// serde calls this for a `skip_serializing_if` field it leaves out.
    fn skip_field(&mut self, key: &'static str) -> Result<(), NotSection> {
        self.fields.push((key, None));
        Ok(())
    }

    fn end(self) -> Result<Node, NotSection> {
        Ok(SectionBuilder::end(self))
    }
}

impl ser::SerializeStructVariant for SectionBuilder {
    type Ok = Node;
    type Error = NotSection;

    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NotSection> {
        self.field(key, value)
    }

    fn skip_field(&mut self, key: &'static str) -> Result<(), NotSection> {
        self.fields.push((key, None));
        Ok(())
    }

    fn end(self) -> Result<Node, NotSection> {
        Ok(SectionBuilder::end(self))
    }
}

/// The methods of [`ToNode`] for values that are not structs.
macro_rules! leaves {
    ($($method:ident($($arg:ty),*);)*) => {
        $(fn $method(self, $(_: $arg),*) -> Result<Node, NotSection> {
            Err(NotSection::Leaf)
        })*
    };
}

impl ser::Serializer for ToNode {
    type Ok = Node;
    type Error = NotSection;
    type SerializeSeq = Impossible<Node, NotSection>;
    type SerializeTuple = Impossible<Node, NotSection>;
    type SerializeTupleStruct = Impossible<Node, NotSection>;
    type SerializeTupleVariant = Impossible<Node, NotSection>;
    type SerializeMap = Impossible<Node, NotSection>;
    type SerializeStruct = SectionBuilder;
    type SerializeStructVariant = SectionBuilder;

    leaves! {
        serialize_bool(bool);
        serialize_i8(i8);
        serialize_i16(i16);
        serialize_i32(i32);
        serialize_i64(i64);
        serialize_i128(i128);
        serialize_u8(u8);
        serialize_u16(u16);
        serialize_u32(u32);
        serialize_u64(u64);
        serialize_u128(u128);
        serialize_f32(f32);
        serialize_f64(f64);
        serialize_char(char);
        serialize_str(&str);
        serialize_bytes(&[u8]);
        serialize_none();
        serialize_unit();
        serialize_unit_struct(&'static str);
        serialize_unit_variant(&'static str, u32, &'static str);
    }

    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<Node, NotSection> {
        Err(NotSection::Leaf)
    }

    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: &T,
    ) -> Result<Node, NotSection> {
        Err(NotSection::Leaf)
    }

    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Node, NotSection> {
        Err(NotSection::Leaf)
    }

    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, NotSection> {
        Err(NotSection::Leaf)
    }

    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, NotSection> {
        Err(NotSection::Leaf)
    }

    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, NotSection> {
        Err(NotSection::Leaf)
    }

    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, NotSection> {
        Err(NotSection::Leaf)
    }

    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, NotSection> {
        Err(NotSection::Leaf)
    }

    fn serialize_struct(self, _: &'static str, len: usize) -> Result<SectionBuilder, NotSection> {
        Ok(SectionBuilder {
            variant: None,
            fields: Vec::with_capacity(len),
        })
    }

    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<SectionBuilder, NotSection> {
        Ok(SectionBuilder {
            variant: Some(variant),
            fields: Vec::with_capacity(len),
        })
    }
}

#[cfg(test)]
mod tests;
