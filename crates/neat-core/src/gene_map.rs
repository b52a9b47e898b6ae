//! [`GeneMap`]: a genome's genes in one key-sorted `Vec`, with the `BTreeMap` methods
//! genomes are used through.
//!
//! Genomes hold tens of genes and are cloned, walked in key order, merged with another
//! genome's genes and dropped once per child per generation; a sorted vector does each
//! of those with one allocation and contiguous memory (a B-tree needs one allocation per
//! node and pointer chasing), and gives the `n`-th gene, which random mutations pick, in
//! O(1). Inserting and removing are O(n) moves of a few hundred bytes at most.

use std::borrow::Borrow;
use std::fmt;
use std::ops::{Index, RangeBounds};

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// An ordered map stored as a key-sorted vector (keys unique). Iteration is in
/// ascending key order, as `BTreeMap`'s, and every method named like a `BTreeMap`
/// method behaves like it.
#[derive(PartialEq, Eq, Hash)]
pub struct GeneMap<K, V> {
    entries: Vec<(K, V)>,
}

/// A clone keeps the original's capacity: the room left for the genes mutations add
/// (see [`GeneMap::copy_from`]) survives copying a population.
impl<K: Clone, V: Clone> Clone for GeneMap<K, V> {
    fn clone(&self) -> Self {
        let mut entries = Vec::with_capacity(self.entries.capacity());
        entries.extend_from_slice(&self.entries);
        Self { entries }
    }

    fn clone_from(&mut self, source: &Self) {
        self.entries.clone_from(&source.entries);
    }
}

impl<K, V> Default for GeneMap<K, V> {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: fmt::Debug, V: fmt::Debug> fmt::Debug for GeneMap<K, V> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_map().entries(self.iter()).finish()
    }
}

impl<K, V> GeneMap<K, V> {
    /// An empty map (no allocation).
    pub const fn new() -> Self {
        Self {
            entries: Vec::new(),
        }
    }

    /// An empty map with room for `n` genes.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            entries: Vec::with_capacity(n),
        }
    }

    /// Makes this map a copy of `other` with room for `extra` more genes, reusing this
    /// map's allocation: a child's genes are copied from a parent into the memory of a
    /// genome that died, and the insertions its mutations make right after (add node, add
    /// connection) do not reallocate.
    pub fn copy_from(&mut self, other: &Self, extra: usize)
    where
        K: Clone,
        V: Clone,
    {
        self.entries.clear();
        self.entries.reserve(other.entries.len() + extra);
        self.entries.extend_from_slice(&other.entries);
    }

    /// Number of genes.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether there are no genes.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Removes every gene.
    pub fn clear(&mut self) {
        self.entries.clear();
    }

    /// The entries in key order.
    pub fn as_slice(&self) -> &[(K, V)] {
        &self.entries
    }

    /// The `i`-th entry in key order (what a uniform random pick of a gene needs).
    pub fn get_index(&self, i: usize) -> Option<(&K, &V)> {
        self.entries.get(i).map(|(k, v)| (k, v))
    }

    /// Mutable access to the `i`-th value in key order.
    pub fn get_index_mut(&mut self, i: usize) -> Option<(&K, &mut V)> {
        self.entries.get_mut(i).map(|(k, v)| (&*k, v))
    }

    /// `(key, value)` pairs in ascending key order.
    pub fn iter(&self) -> Iter<'_, K, V> {
        self.entries.iter().map(pair_ref)
    }

    /// `(key, mutable value)` pairs in ascending key order.
    pub fn iter_mut(&mut self) -> IterMut<'_, K, V> {
        self.entries.iter_mut().map(pair_mut)
    }

    /// Keys in ascending order.
    pub fn keys(&self) -> impl DoubleEndedIterator<Item = &K> + ExactSizeIterator + Clone + '_ {
        self.entries.iter().map(|(k, _)| k)
    }

    /// Values in ascending key order.
    pub fn values(&self) -> impl DoubleEndedIterator<Item = &V> + ExactSizeIterator + Clone + '_ {
        self.entries.iter().map(|(_, v)| v)
    }

    /// Mutable values in ascending key order.
    pub fn values_mut(
        &mut self,
    ) -> impl DoubleEndedIterator<Item = &mut V> + ExactSizeIterator + '_ {
        self.entries.iter_mut().map(|(_, v)| v)
    }

    /// Keys in ascending order, consuming the map.
    pub fn into_keys(self) -> impl DoubleEndedIterator<Item = K> + ExactSizeIterator {
        self.entries.into_iter().map(|(k, _)| k)
    }

    /// Values in ascending key order, consuming the map.
    pub fn into_values(self) -> impl DoubleEndedIterator<Item = V> + ExactSizeIterator {
        self.entries.into_iter().map(|(_, v)| v)
    }

    /// The entry with the smallest key.
    pub fn first_key_value(&self) -> Option<(&K, &V)> {
        self.entries.first().map(pair_ref)
    }

    /// The entry with the largest key.
    pub fn last_key_value(&self) -> Option<(&K, &V)> {
        self.entries.last().map(pair_ref)
    }

    /// Keeps only the entries for which `keep(key, value)` is true, in key order.
    pub fn retain(&mut self, mut keep: impl FnMut(&K, &mut V) -> bool) {
        self.entries.retain_mut(|(k, v)| keep(k, v));
    }
}

impl<K: Ord, V> GeneMap<K, V> {
    fn position<Q: Ord + ?Sized>(&self, key: &Q) -> Result<usize, usize>
    where
        K: Borrow<Q>,
    {
        self.entries.binary_search_by(|(k, _)| k.borrow().cmp(key))
    }

    /// The value under `key`.
    pub fn get<Q: Ord + ?Sized>(&self, key: &Q) -> Option<&V>
    where
        K: Borrow<Q>,
    {
        self.position(key).ok().map(|i| &self.entries[i].1)
    }

    /// The entry under `key`.
    pub fn get_key_value<Q: Ord + ?Sized>(&self, key: &Q) -> Option<(&K, &V)>
    where
        K: Borrow<Q>,
    {
        self.position(key).ok().map(|i| pair_ref(&self.entries[i]))
    }

    /// Mutable access to the value under `key`.
    pub fn get_mut<Q: Ord + ?Sized>(&mut self, key: &Q) -> Option<&mut V>
    where
        K: Borrow<Q>,
    {
        self.position(key).ok().map(|i| &mut self.entries[i].1)
    }

    /// Whether `key` has a value.
    pub fn contains_key<Q: Ord + ?Sized>(&self, key: &Q) -> bool
    where
        K: Borrow<Q>,
    {
        self.position(key).is_ok()
    }

    /// Sets the value under `key`, returning the old one.
    pub fn insert(&mut self, key: K, value: V) -> Option<V> {
        match self.position(&key) {
            Ok(i) => Some(std::mem::replace(&mut self.entries[i].1, value)),
            Err(i) => {
                self.entries.insert(i, (key, value));
                None
            }
        }
    }

    /// Removes the value under `key` and returns it.
    pub fn remove<Q: Ord + ?Sized>(&mut self, key: &Q) -> Option<V>
    where
        K: Borrow<Q>,
    {
        self.position(key).ok().map(|i| self.entries.remove(i).1)
    }

    /// The entry for `key`, to read, insert or update in place.
    pub fn entry(&mut self, key: K) -> Entry<'_, K, V> {
        let position = self.position(&key);
        Entry {
            map: self,
            key,
            position,
        }
    }

    /// The entries whose keys lie in `range`, in ascending key order.
    pub fn range<R: RangeBounds<K>>(&self, range: R) -> Iter<'_, K, V> {
        use std::ops::Bound::{Excluded, Included, Unbounded};
        let start = match range.start_bound() {
            Included(k) => self.entries.partition_point(|(x, _)| x < k),
            Excluded(k) => self.entries.partition_point(|(x, _)| x <= k),
            Unbounded => 0,
        };
        let end = match range.end_bound() {
            Included(k) => self.entries.partition_point(|(x, _)| x <= k),
            Excluded(k) => self.entries.partition_point(|(x, _)| x < k),
            Unbounded => self.entries.len(),
        };
        self.entries[start..end.max(start)].iter().map(pair_ref)
    }

    /// Builds the map from entries already in strictly ascending key order (checked;
    /// anything else is sorted, later duplicates winning as with `insert`).
    fn from_entries(mut entries: Vec<(K, V)>) -> Self {
        if !entries.windows(2).all(|w| w[0].0 < w[1].0) {
            // Stable: among equal keys the last inserted comes last and is kept.
            entries.sort_by(|a, b| a.0.cmp(&b.0));
            let mut deduped: Vec<(K, V)> = Vec::with_capacity(entries.len());
            for e in entries {
                match deduped.last_mut() {
                    Some(last) if last.0 == e.0 => *last = e,
                    _ => deduped.push(e),
                }
            }
            entries = deduped;
        }
        Self { entries }
    }
}

/// A vacant or occupied place in a [`GeneMap`] (as `btree_map::Entry`).
#[derive(Debug)]
pub struct Entry<'a, K, V> {
    map: &'a mut GeneMap<K, V>,
    key: K,
    position: Result<usize, usize>,
}

impl<'a, K: Ord, V> Entry<'a, K, V> {
    /// The value, inserting `default` first if there is none.
    pub fn or_insert(self, default: V) -> &'a mut V {
        self.or_insert_with(|| default)
    }

    /// The value, inserting `default()` first if there is none.
    pub fn or_insert_with(self, default: impl FnOnce() -> V) -> &'a mut V {
        let i = match self.position {
            Ok(i) => i,
            Err(i) => {
                self.map.entries.insert(i, (self.key, default()));
                i
            }
        };
        &mut self.map.entries[i].1
    }

    /// The value, inserting `V::default()` first if there is none.
    pub fn or_default(self) -> &'a mut V
    where
        V: Default,
    {
        self.or_insert_with(V::default)
    }

    /// Applies `f` to the value if there is one.
    pub fn and_modify(self, f: impl FnOnce(&mut V)) -> Self {
        if let Ok(i) = self.position {
            f(&mut self.map.entries[i].1);
        }
        self
    }

    /// The entry's key.
    pub fn key(&self) -> &K {
        &self.key
    }
}

/// Iterator over `(&key, &value)` in key order.
pub type Iter<'a, K, V> =
    std::iter::Map<std::slice::Iter<'a, (K, V)>, fn(&'a (K, V)) -> (&'a K, &'a V)>;
/// Iterator over `(&key, &mut value)` in key order.
pub type IterMut<'a, K, V> =
    std::iter::Map<std::slice::IterMut<'a, (K, V)>, fn(&'a mut (K, V)) -> (&'a K, &'a mut V)>;

fn pair_ref<K, V>((k, v): &(K, V)) -> (&K, &V) {
    (k, v)
}

fn pair_mut<K, V>((k, v): &mut (K, V)) -> (&K, &mut V) {
    (k, v)
}

impl<K: Ord, V> Index<&K> for GeneMap<K, V> {
    type Output = V;

    /// The value under `key`; panics if there is none (as `BTreeMap`).
    fn index(&self, key: &K) -> &V {
        self.get(key).expect("no entry found for key")
    }
}

impl<K: Ord, V> FromIterator<(K, V)> for GeneMap<K, V> {
    fn from_iter<I: IntoIterator<Item = (K, V)>>(iter: I) -> Self {
        Self::from_entries(iter.into_iter().collect())
    }
}

impl<K: Ord, V, const N: usize> From<[(K, V); N]> for GeneMap<K, V> {
    fn from(entries: [(K, V); N]) -> Self {
        Self::from_iter(entries)
    }
}

impl<K: Ord, V> Extend<(K, V)> for GeneMap<K, V> {
    fn extend<I: IntoIterator<Item = (K, V)>>(&mut self, iter: I) {
        for (k, v) in iter {
            self.insert(k, v);
        }
    }
}

impl<K, V> IntoIterator for GeneMap<K, V> {
    type Item = (K, V);
    type IntoIter = std::vec::IntoIter<(K, V)>;

    fn into_iter(self) -> Self::IntoIter {
        self.entries.into_iter()
    }
}

impl<'a, K, V> IntoIterator for &'a GeneMap<K, V> {
    type Item = (&'a K, &'a V);
    type IntoIter = Iter<'a, K, V>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl<'a, K, V> IntoIterator for &'a mut GeneMap<K, V> {
    type Item = (&'a K, &'a mut V);
    type IntoIter = IterMut<'a, K, V>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter_mut()
    }
}

/// Serialised as a map in key order, exactly as a `BTreeMap`.
impl<K: Serialize, V: Serialize> Serialize for GeneMap<K, V> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.len()))?;
        for (k, v) in self {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de, K: Deserialize<'de> + Ord, V: Deserialize<'de>> Deserialize<'de> for GeneMap<K, V> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct MapVisitor<K, V>(std::marker::PhantomData<(K, V)>);
        impl<'de, K: Deserialize<'de> + Ord, V: Deserialize<'de>> Visitor<'de> for MapVisitor<K, V> {
            type Value = GeneMap<K, V>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map of genes")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut access: A) -> Result<Self::Value, A::Error> {
                let mut entries = Vec::with_capacity(access.size_hint().unwrap_or(0).min(4096));
                while let Some((k, v)) = access.next_entry()? {
                    entries.push((k, v));
                }
                Ok(GeneMap::from_entries(entries))
            }
        }
        deserializer.deserialize_map(MapVisitor(std::marker::PhantomData))
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use proptest::prelude::*;

    use super::*;

    #[derive(Debug, Clone)]
    enum Op {
        Insert(i8, u8),
        Remove(i8),
        Retain(i8),
        Entry(i8, u8),
    }

    fn op() -> impl Strategy<Value = Op> {
        prop_oneof![
            (any::<i8>(), any::<u8>()).prop_map(|(k, v)| Op::Insert(k, v)),
            any::<i8>().prop_map(Op::Remove),
            any::<i8>().prop_map(Op::Retain),
            (any::<i8>(), any::<u8>()).prop_map(|(k, v)| Op::Entry(k, v)),
        ]
    }

    proptest! {
        /// Every operation agrees with `BTreeMap`'s, and so do iteration and lookups.
        #[test]
        fn behaves_like_a_btreemap(ops in proptest::collection::vec(op(), 0..60), lo in any::<i8>(), hi in any::<i8>()) {
            let mut ours: GeneMap<i8, u8> = GeneMap::new();
            let mut theirs: BTreeMap<i8, u8> = BTreeMap::new();
            for op in ops {
                match op {
                    Op::Insert(k, v) => prop_assert_eq!(ours.insert(k, v), theirs.insert(k, v)),
                    Op::Remove(k) => prop_assert_eq!(ours.remove(&k), theirs.remove(&k)),
                    Op::Retain(m) => {
                        ours.retain(|k, _| k % 3 != m % 3);
                        theirs.retain(|k, _| k % 3 != m % 3);
                    }
                    Op::Entry(k, v) => {
                        let e = ours.entry(k).or_insert(v);
                        *e = e.wrapping_add(1);
                        let e = theirs.entry(k).or_insert(v);
                        *e = e.wrapping_add(1);
                    }
                }
            }
            prop_assert_eq!(ours.iter().collect::<Vec<_>>(), theirs.iter().collect::<Vec<_>>());
            prop_assert_eq!(ours.len(), theirs.len());
            prop_assert_eq!(ours.last_key_value(), theirs.last_key_value());
            for k in [lo, hi] {
                prop_assert_eq!(ours.get(&k), theirs.get(&k));
            }
            if lo <= hi {
                prop_assert_eq!(ours.range(lo..=hi).collect::<Vec<_>>(), theirs.range(lo..=hi).collect::<Vec<_>>());
                prop_assert_eq!(ours.range(lo..hi).collect::<Vec<_>>(), theirs.range(lo..hi).collect::<Vec<_>>());
            }
            let rebuilt: GeneMap<i8, u8> = theirs.clone().into_iter().rev().collect();
            prop_assert_eq!(&rebuilt, &ours);
        }
    }

    #[test]
    fn collect_keeps_the_last_duplicate_and_serialises_like_a_btreemap() {
        let m: GeneMap<i64, &str> = [(3, "a"), (1, "b"), (3, "c")].into_iter().collect();
        assert_eq!(m.iter().collect::<Vec<_>>(), vec![(&1, &"b"), (&3, &"c")]);
        let b: BTreeMap<i64, &str> = [(1, "b"), (3, "c")].into();
        assert_eq!(
            postcard::to_allocvec(&m).unwrap(),
            postcard::to_allocvec(&b).unwrap()
        );
        let back: GeneMap<i64, String> =
            postcard::from_bytes(&postcard::to_allocvec(&b).unwrap()).unwrap();
        assert_eq!(back[&3], "c");
        assert_eq!(format!("{m:?}"), format!("{b:?}"));
    }
}
