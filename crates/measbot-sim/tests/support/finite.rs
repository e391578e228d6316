//! Finds the non-finite numbers of a serializable value: serde_json would write them as null,
//! indistinguishable from an absent value. Shared by measbot-sim's tests/robustness.rs and the
//! app's tests/input_robustness.rs (`#[path]`-included by both).
use serde::ser::{self, Serialize};
use std::cell::RefCell;
use std::fmt;

/// The paths (`/modes/0/damping_ratio = NaN`) of every non-finite number in `v`.
pub fn non_finite<T: Serialize>(v: &T) -> Vec<String> {
    let bad = RefCell::new(Vec::new());
    // the walk records what it finds in `bad`; its own Result carries nothing
    v.serialize(Walk {
        path: String::new(),
        bad: &bad,
        next: 0,
        key: String::new(),
    })
    .ok();
    bad.into_inner()
}

#[derive(Debug)]
pub struct Never;
impl fmt::Display for Never {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("custom serialization error")
    }
}
impl std::error::Error for Never {}
impl ser::Error for Never {
    fn custom<T: fmt::Display>(_: T) -> Self {
        Never
    }
}

pub struct Walk<'a> {
    path: String,
    bad: &'a RefCell<Vec<String>>,
    next: usize,
    key: String,
}

type R = Result<(), Never>;

impl<'a> Walk<'a> {
    fn child(&self, segment: impl fmt::Display) -> Walk<'a> {
        Walk {
            path: format!("{}/{segment}", self.path),
            bad: self.bad,
            next: 0,
            key: String::new(),
        }
    }
    fn element(&mut self) -> Walk<'a> {
        self.next += 1;
        self.child(self.next - 1)
    }
    fn number(&self, v: f64) -> R {
        if !v.is_finite() {
            self.bad.borrow_mut().push(format!("{} = {v}", self.path));
        }
        Ok(())
    }
}

macro_rules! ignore {
    ($($f:ident: $t:ty),*) => { $(fn $f(self, _: $t) -> R { Ok(()) })* };
}

impl<'a> ser::Serializer for Walk<'a> {
    type Ok = ();
    type Error = Never;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;
    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8], serialize_unit_struct: &'static str);
    fn serialize_f32(self, v: f32) -> R {
        self.number(v.into())
    }
    fn serialize_f64(self, v: f64) -> R {
        self.number(v)
    }
    fn serialize_none(self) -> R {
        Ok(())
    }
    fn serialize_unit(self) -> R {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> R {
        Ok(())
    }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> R {
        v.serialize(self)
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, v: &T) -> R {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(self, _: &'static str, _: u32, variant: &'static str, v: &T) -> R {
        v.serialize(self.child(variant))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, variant: &'static str, _: usize) -> Result<Self, Never> {
        Ok(self.child(variant))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, variant: &'static str, _: usize) -> Result<Self, Never> {
        Ok(self.child(variant))
    }
}

macro_rules! sequence {
    ($($tr:ident :: $f:ident),*) => {$(
        impl ser::$tr for Walk<'_> {
            type Ok = ();
            type Error = Never;
            fn $f<T: ?Sized + Serialize>(&mut self, v: &T) -> R {
                v.serialize(self.element())
            }
            fn end(self) -> R {
                Ok(())
            }
        }
    )*};
}
sequence!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Walk<'_> {
    type Ok = ();
    type Error = Never;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, k: &T) -> R {
        self.key = serde_json::to_string(k).unwrap_or_default().trim_matches('"').to_string();
        Ok(())
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, v: &T) -> R {
        v.serialize(self.child(self.key.clone()))
    }
    fn end(self) -> R {
        Ok(())
    }
}

macro_rules! fields {
    ($($tr:ident),*) => {$(
        impl ser::$tr for Walk<'_> {
            type Ok = ();
            type Error = Never;
            fn serialize_field<T: ?Sized + Serialize>(&mut self, name: &'static str, v: &T) -> R {
                v.serialize(self.child(name))
            }
            fn end(self) -> R {
                Ok(())
            }
        }
    )*};
}
fields!(SerializeStruct, SerializeStructVariant);

#[test]
fn finds_what_serde_json_would_write_as_null() {
    #[derive(serde::Serialize)]
    struct S {
        a: f64,
        b: Vec<Option<f64>>,
        c: std::collections::BTreeMap<String, (f64, f32)>,
    }
    let s = S {
        a: f64::NAN,
        b: vec![Some(1.0), None, Some(f64::INFINITY)],
        c: [("x".to_string(), (0.0, f32::NEG_INFINITY))].into_iter().collect(),
    };
    assert_eq!(non_finite(&s), ["/a = NaN", "/b/2 = inf", "/c/x/1 = -inf"]);
    assert!(non_finite(&(1.0, [2.0f32], "x")).is_empty());
}
