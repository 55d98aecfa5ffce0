//! A model's parameters as a map by name, for the generated `Serialize` and
//! `Deserialize` (feature `serde`): every parameter, by the names of
//! [`ModelInfo::parameters`]; an unknown name or a missing one is an error that names
//! it (and lists the known ones).

use crate::ModelInfo;
use serde::de::{Error as _, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserializer, Serializer};
use std::fmt;

/// Serialize a model as a map of its parameters' values by name.
///
/// # Errors
/// The serializer's.
pub fn serialize<M: ModelInfo, S: Serializer>(m: &M, s: S) -> Result<S::Ok, S::Error> {
    let ps = M::parameters();
    let mut map = s.serialize_map(Some(ps.len()))?;
    for p in ps {
        map.serialize_entry(p.name, &(p.get)(m))?;
    }
    map.end()
}

/// The parameters' values, in [`ModelInfo::parameters`] order, from a map by name.
///
/// # Errors
/// An unknown name (with the known ones), a name given twice, a missing name, a value
/// that is not a finite number.
pub fn deserialize<'de, M: ModelInfo, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<[f64; N], D::Error> {
    struct V<M, const N: usize>(std::marker::PhantomData<M>);
    impl<'de, M: ModelInfo, const N: usize> Visitor<'de> for V<M, N> {
        type Value = [f64; N];
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "a map of the parameters of `{}` by name", M::NAME)
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<[f64; N], A::Error> {
            let ps = M::parameters();
            let mut out = [f64::NAN; N];
            let mut seen = [false; N];
            while let Some(key) = map.next_key::<String>()? {
                let Some(i) = ps.iter().position(|p| p.name == key) else {
                    let known: Vec<&str> = ps.iter().map(|p| p.name).collect();
                    return Err(A::Error::custom(format!(
                        "`{key}` is not a parameter of `{}`; its parameters are {}",
                        M::NAME,
                        known.join(", ")
                    )));
                };
                if i >= N || seen[i] {
                    return Err(A::Error::custom(format!("`{key}` is given twice")));
                }
                let v: f64 = map.next_value()?;
                if !v.is_finite() {
                    return Err(A::Error::custom(format!("`{key}` is {v}: not finite")));
                }
                out[i] = v;
                seen[i] = true;
            }
            if let Some(i) = seen.iter().position(|s| !s) {
                return Err(A::Error::custom(format!(
                    "`{}` is missing: every parameter of `{}` is needed",
                    ps.get(i).map_or("?", |p| p.name),
                    M::NAME
                )));
            }
            Ok(out)
        }
    }
    d.deserialize_map(V::<M, N>(std::marker::PhantomData))
}
