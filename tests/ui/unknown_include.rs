// Including a model that is not declared where the path says: rustc reports the
// missing replay macro `__kane_model_Nope`, spanned on the model's name.
kane::model! {
    model Assembly {
        include crate::parts::Nope as lead;
    }
}

mod parts {}

fn main() {}
