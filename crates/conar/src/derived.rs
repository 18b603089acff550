//! Caches inside the model's state.

/// A value computed from the serialised state and rebuilt when absent (after loading a state):
/// never saved (`#[serde(skip)]` where it is used), and equal whatever it holds, since it is a
/// function of the rest.
#[derive(Clone, Debug, Default)]
pub(crate) struct Derived<T>(pub T);

impl<T> PartialEq for Derived<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}
