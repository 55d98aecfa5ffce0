//! A per-call memo keyed by node id, without hashing.
//!
//! Traversals memoise one value per visited node. A hash map costs a hash, a probe and
//! a rehash on growth per node; [`IdMap`] instead keeps the values in a vector, in
//! insertion order, and finds them through a dense `id -> slot` index. The index is
//! borrowed from the context (one `u32` per node, all zero between calls), so a call on a
//! small expression in a large context does not allocate or clear the whole index.

use crate::{Context, Id};

/// A map from node ids to values for the duration of one operation.
///
/// Obtain it with [`Context::id_map`] and hand it back with [`Context::release`]; a map
/// that is dropped instead (say, on an error path) only costs the next call a fresh
/// index. Nested operations are safe: while one map holds the context's index, another
/// one simply allocates its own.
pub(crate) struct IdMap<T> {
    /// `index[id]` is one more than the position of `id`'s value, or zero.
    index: Vec<u32>,
    values: Vec<(Id, T)>,
}

impl<T> IdMap<T> {
    /// The value stored for `id`.
    pub(crate) fn get(&self, id: Id) -> Option<&T> {
        match self.index.get(id.index()) {
            Some(&slot) if slot > 0 => Some(&self.values[slot as usize - 1].1),
            _ => None,
        }
    }

    /// The value stored for `id`, to modify in place.
    pub(crate) fn get_mut(&mut self, id: Id) -> Option<&mut T> {
        match self.index.get(id.index()) {
            Some(&slot) if slot > 0 => Some(&mut self.values[slot as usize - 1].1),
            _ => None,
        }
    }

    /// Store `value` for `id`, replacing an earlier value.
    pub(crate) fn insert(&mut self, id: Id, value: T) {
        if id.index() >= self.index.len() {
            self.index.resize(id.index() + 1, 0);
        }
        match self.index[id.index()] {
            0 => {
                self.values.push((id, value));
                self.index[id.index()] = self.values.len() as u32;
            }
            slot => self.values[slot as usize - 1].1 = value,
        }
    }
}

impl Context {
    /// An empty [`IdMap`] with room for `capacity` values, using the context's scratch
    /// index when it is free.
    pub(crate) fn id_map<T>(&self, capacity: usize) -> IdMap<T> {
        let mut index = self.id_index.take();
        if index.len() < self.nodes.len() {
            index.resize(self.nodes.len(), 0);
        }
        IdMap {
            index,
            values: Vec::with_capacity(capacity),
        }
    }

    /// Hand a map's index back to the context (cleared), for the next operation to reuse.
    pub(crate) fn release<T>(&self, map: IdMap<T>) {
        let IdMap { mut index, values } = map;
        for (id, _) in &values {
            index[id.index()] = 0;
        }
        drop(values);
        // Keep the larger of this index and one a nested operation may have put back.
        let other = self.id_index.take();
        self.id_index.set(if other.len() > index.len() {
            other
        } else {
            index
        });
    }
}
