//! The generated `Serialize` and `Deserialize` (the `kane` crate's feature `serde`, on
//! here through `cli`): a model is a map of its parameters by name, and back; an
//! unknown or a missing name is an error naming it.

use models::{Bogie, Wheelset};

#[test]
fn a_model_round_trips_through_json() {
    let w = Wheelset::paper();
    let text = serde_json::to_string(&w).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["lambda"], 0.05);
    assert_eq!(
        v.as_object().unwrap().len(),
        Wheelset::PARAMETERS.len(),
        "{text}"
    );
    let back: Wheelset = serde_json::from_str(&text).unwrap();
    assert_eq!(back, w);
    let b = Bogie::paper();
    let back: Bogie = serde_json::from_str(&serde_json::to_string(&b).unwrap()).unwrap();
    assert_eq!(back, b);
}

#[test]
fn unknown_and_missing_names_are_refused() {
    let mut v = serde_json::to_value(Wheelset::paper()).unwrap();
    v.as_object_mut().unwrap().insert("mass".into(), 1.0.into());
    let e = serde_json::from_value::<Wheelset>(v.clone())
        .unwrap_err()
        .to_string();
    assert!(e.contains("`mass` is not a parameter of `Wheelset`"), "{e}");
    assert!(e.contains("k_y"), "the known names: {e}");
    let obj = v.as_object_mut().unwrap();
    obj.remove("mass");
    obj.remove("f22");
    let e = serde_json::from_value::<Wheelset>(v)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`f22` is missing"), "{e}");
}
