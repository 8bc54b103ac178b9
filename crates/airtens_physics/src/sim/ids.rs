//! Handles to a simulation's elements and the storage behind them.
//!
//! An [`Id`] is a slot index plus a generation: a removed element's handle
//! never reaches the element that later takes its slot. [`Slots`] keeps the
//! elements of one kind and remembers the order they were added in, which is
//! the order they are simulated in (so a trajectory never depends on how slots
//! were reused).

use std::fmt;
use std::marker::PhantomData;

/// A handle to an element of kind `T` in a [`crate::sim::Simulation`].
pub struct Id<T> {
    index: u32,
    generation: u32,
    kind: PhantomData<fn() -> T>,
}

impl<T> Id<T> {
    /// The slot index (unique among live elements of this kind).
    pub fn index(self) -> u32 {
        self.index
    }
}

impl<T> Clone for Id<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Id<T> {}
impl<T> PartialEq for Id<T> {
    fn eq(&self, other: &Self) -> bool {
        (self.index, self.generation) == (other.index, other.generation)
    }
}
impl<T> Eq for Id<T> {}
impl<T> std::hash::Hash for Id<T> {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        (self.index, self.generation).hash(state);
    }
}
impl<T> fmt::Debug for Id<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}v{}", self.index, self.generation)
    }
}

/// Elements of one kind by handle, in the order they were added.
#[derive(Clone, Debug)]
pub struct Slots<T> {
    entries: Vec<(u32, Option<T>)>,
    free: Vec<u32>,
    /// Handles in the order they were added, removed ones among them until
    /// they are more than the live ones (then the list is compacted: a
    /// removal costs O(1) on average, not a pass over the list).
    order: Vec<Id<T>>,
    /// How many handles in `order` are dead.
    dead: usize,
}

impl<T> Default for Slots<T> {
    fn default() -> Self {
        Slots {
            entries: Vec::new(),
            free: Vec::new(),
            order: Vec::new(),
            dead: 0,
        }
    }
}

impl<T> Slots<T> {
    /// Stores `value` and returns its handle.
    pub fn insert(&mut self, value: T) -> Id<T> {
        let index = match self.free.pop() {
            Some(i) => {
                let entry = &mut self.entries[i as usize];
                entry.0 += 1;
                entry.1 = Some(value);
                i
            }
            None => {
                self.entries.push((0, Some(value)));
                (self.entries.len() - 1) as u32
            }
        };
        let id = Id {
            index,
            generation: self.entries[index as usize].0,
            kind: PhantomData,
        };
        self.order.push(id);
        id
    }

    /// Removes and returns the element, if the handle is live.
    pub fn remove(&mut self, id: Id<T>) -> Option<T> {
        let entry = self.entries.get_mut(id.index as usize)?;
        if entry.0 != id.generation {
            return None;
        }
        let value = entry.1.take()?;
        self.free.push(id.index);
        self.dead += 1;
        if self.dead * 2 > self.order.len() {
            let entries = &self.entries;
            self.order
                .retain(|o| matches!(entries[o.index as usize], (g, Some(_)) if g == o.generation));
            self.dead = 0;
        }
        Some(value)
    }

    /// The element, if the handle is live.
    pub fn get(&self, id: Id<T>) -> Option<&T> {
        match self.entries.get(id.index as usize) {
            Some((g, Some(v))) if *g == id.generation => Some(v),
            _ => None,
        }
    }

    /// The element, mutably, if the handle is live.
    pub fn get_mut(&mut self, id: Id<T>) -> Option<&mut T> {
        match self.entries.get_mut(id.index as usize) {
            Some((g, Some(v))) if *g == id.generation => Some(v),
            _ => None,
        }
    }

    /// Whether the handle is live.
    pub fn contains(&self, id: Id<T>) -> bool {
        self.get(id).is_some()
    }

    /// Live handles in the order they were added.
    pub fn ids(&self) -> impl Iterator<Item = Id<T>> + '_ {
        self.iter().map(|(id, _)| id)
    }

    /// Live elements in the order they were added.
    pub fn iter(&self) -> impl Iterator<Item = (Id<T>, &T)> {
        self.order
            .iter()
            .filter_map(|&id| Some((id, self.get(id)?)))
    }

    /// Calls `f` on every live element, mutably, in the order they were added.
    pub fn for_each_mut(&mut self, mut f: impl FnMut(Id<T>, &mut T)) {
        for &id in &self.order {
            if let (g, Some(value)) = &mut self.entries[id.index as usize]
                && *g == id.generation
            {
                f(id, value);
            }
        }
    }

    /// Every live element, mutably, in the order they were added (the order
    /// [`Self::for_each_mut`] visits them), to share out among threads.
    pub(crate) fn values_mut(&mut self) -> Vec<(Id<T>, &mut T)> {
        let mut by_slot: Vec<(u32, Option<&mut T>)> = self
            .entries
            .iter_mut()
            .map(|(generation, value)| (*generation, value.as_mut()))
            .collect();
        self.order
            .iter()
            .filter_map(|&id| match &mut by_slot[id.index as usize] {
                (g, value) if *g == id.generation => Some((id, value.take()?)),
                _ => None,
            })
            .collect()
    }

    /// Number of live elements.
    pub fn len(&self) -> usize {
        self.order.len() - self.dead
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Removes everything (handles given out so far stay dead).
    pub fn clear(&mut self) {
        let live: Vec<Id<T>> = self.ids().collect();
        for id in live {
            self.entries[id.index as usize].1 = None;
            self.free.push(id.index);
        }
        self.order.clear();
        self.dead = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_removed_handle_never_reaches_the_slot_s_next_element() {
        let mut s = Slots::default();
        let a = s.insert("a");
        let b = s.insert("b");
        assert_eq!(s.remove(a), Some("a"));
        assert_eq!(s.remove(a), None);
        let c = s.insert("c");
        assert_eq!(c.index(), a.index());
        assert_eq!(s.get(a), None);
        assert_eq!(s.get(c), Some(&"c"));
        // Insertion order, not slot order.
        assert_eq!(s.ids().collect::<Vec<_>>(), [b, c]);
        s.clear();
        assert!(s.is_empty() && s.get(b).is_none());
        let d = s.insert("d");
        assert_ne!(d, b);
        assert_eq!(s.iter().map(|(_, v)| *v).collect::<Vec<_>>(), ["d"]);
    }
}
