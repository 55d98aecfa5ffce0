//! Buffers kept per thread between calls: a workspace a call hands back is the next
//! call's, so calls made in a loop (a sweep of critical speeds) allocate their
//! buffers once per thread instead of once per call.

use std::cell::RefCell;
use std::thread::LocalKey;

/// A thread's spare value of one type.
pub(crate) type Slot<T> = LocalKey<RefCell<Option<T>>>;

/// The spare value in `slot`, else a new one.
pub(crate) fn take<T: Default>(slot: &'static Slot<T>) -> T {
    slot.with_borrow_mut(Option::take).unwrap_or_default()
}

/// Keeps `value` in `slot` for the thread's next [`take`].
pub(crate) fn give<T>(slot: &'static Slot<T>, value: T) {
    slot.with_borrow_mut(|spare| *spare = Some(value));
}
