use crate::fri::state_cache::StateKey;
use hashbrown::HashTable;
use rustc_hash::FxHasher;
use std::hash::Hasher;

/// Tile coding as Sutton's `tiles3`: `tilings` offset grids over the scaled state, each tile of
/// each tiling (with the action) one binary feature, indexed by order of first sight in a
/// table of `memory` entries; past that, by a fixed hash modulo `memory` (and counted).
///
/// The state is scaled so that a tile is one unit wide (`x * tiles / (hi - lo)`); tiling `t`
/// is displaced by `t (1, 3, 5, …) / tilings` tile widths, the asymmetric offsets of
/// Miller and Glanz that `tiles3` uses.
///
/// The coder remembers the tiles of the last two states it was asked about, for each action
/// asked: a Sarsa step asks for the new state's actions, then updates the pair of the state
/// before. A remembered tile's index never changes, so the memo gives what a new lookup would.
///
/// # Examples
/// ```
/// use hfriq::baseline::TileCoder;
/// let mut coder = TileCoder::new(8, vec![(-1.2, 0.6), (-0.07, 0.07)], vec![8, 8], 4096);
/// let mut features = Vec::new();
/// coder.features(&[-0.5, 0.0], 0, &mut features);
/// assert_eq!(features, (0..8).collect::<Vec<_>>(), "eight new tiles, one per tiling");
/// coder.features(&[-0.5, 0.0], 0, &mut features);
/// assert_eq!(features, (0..8).collect::<Vec<_>>(), "the same state, the same tiles");
/// coder.features(&[-0.5, 0.0], 1, &mut features);
/// assert_eq!(features[0], 8, "another action, other tiles");
/// ```
#[derive(Debug, Clone)]
pub struct TileCoder {
    tilings: usize,
    /// `(lo, tiles / (hi - lo))` per state dimension.
    scales: Vec<(f64, f64)>,
    memory: usize,
    /// The coordinates of every tile in the table, in order of first sight: `width` words
    /// each (the tiling, the tile in each state dimension, the action).
    tiles: Vec<i64>,
    width: usize,
    /// Each tile's place in `tiles`, found by the hash of its coordinates.
    table: HashTable<u32>,
    collisions: u64,
    /// `floor(x * tilings)` of each scaled coordinate (scratch).
    quantised: Vec<i64>,
    /// The last two states' tiles, the most recent first.
    memo: [StateTiles; 2],
}

/// One state's tiles: per tiling its coordinates without the action and their hash, and the
/// feature indices of each action asked so far.
#[derive(Debug, Clone, Default)]
struct StateTiles {
    /// The state's coordinates, bit for bit; empty while unused.
    key: StateKey,
    /// `width - 1` words a tiling: the tiling and the tile in each state dimension.
    coords: Vec<i64>,
    hashes: Vec<u64>,
    /// Per tiling, the FNV-1a state of its coordinates without the action: filled once the
    /// table is full, when every new tile's index is its hash.
    fnv_prefixes: Vec<u64>,
    /// `tilings` indices an action, valid where `known`.
    features: Vec<usize>,
    known: Vec<bool>,
}

impl TileCoder {
    /// A coder of `tilings` tilings with `tiles[k]` tiles over `bounds[k]` in state dimension
    /// `k`, indexing at most `memory` features.
    pub fn new(tilings: usize, bounds: Vec<(f64, f64)>, tiles: Vec<usize>, memory: usize) -> Self {
        let scales = bounds.iter().zip(&tiles).map(|(&(lo, hi), &n)| (lo, n as f64 / (hi - lo))).collect();
        Self {
            tilings,
            scales,
            memory,
            tiles: Vec::new(),
            width: bounds.len() + 2,
            table: HashTable::new(),
            collisions: 0,
            quantised: Vec::with_capacity(bounds.len()),
            memo: Default::default(),
        }
    }

    /// The feature indices (one per tiling, each below `memory`) of `state` and `action`,
    /// into `out`.
    pub fn features(&mut self, state: &[f64], action: usize, out: &mut Vec<usize>) {
        out.clear();
        out.extend_from_slice(self.tiles_of(state, action));
    }

    /// The feature indices (one per tiling, each below `memory`) of `state` and `action`.
    pub fn tiles_of(&mut self, state: &[f64], action: usize) -> &[usize] {
        if !self.memo[0].key.is(state) {
            self.memo.swap(0, 1);
            if !self.memo[0].key.is(state) {
                self.quantise_into_front(state);
            }
        }
        let t = self.tilings;
        let front = &mut self.memo[0];
        if front.known.len() <= action {
            front.known.resize(action + 1, false);
            front.features.resize((action + 1) * t, 0);
        }
        if !front.known[action] {
            // The tiles are looked up tiling by tiling, as without the memo: the order of
            // first sight, and with it every index, is the same.
            for tiling in 0..t {
                let front = &self.memo[0];
                let hash = finish(front.hashes[tiling], action);
                let index = self.index(tiling, action, hash);
                self.memo[0].features[action * t + tiling] = index;
            }
            self.memo[0].known[action] = true;
        }
        &self.memo[0].features[action * t..(action + 1) * t]
    }

    /// Make the front memo the tiles of `state`, no action asked yet.
    fn quantise_into_front(&mut self, state: &[f64]) {
        let n = self.tilings as f64;
        self.quantised.clear();
        self.quantised
            .extend(self.scales.iter().zip(state).map(|(&(lo, scale), &x)| ((x - lo) * scale * n).floor() as i64));
        let tilings = self.tilings as i64;
        let front = &mut self.memo[0];
        front.key.set(state);
        front.coords.clear();
        front.hashes.clear();
        front.fnv_prefixes.clear();
        front.known.fill(false);
        let full = self.tiles.len() / self.width >= self.memory;
        for tiling in 0..tilings {
            let start = front.coords.len();
            let mut offset = tiling;
            for &q in &self.quantised {
                front.coords.push((q + offset).div_euclid(tilings));
                offset += 2 * tiling;
            }
            let tile = &front.coords[start..];
            front.hashes.push(state_part_hash(tiling, tile));
            if full {
                front.fnv_prefixes.push(fnv_prefix(tiling, tile));
            }
        }
    }

    /// The index of `tiling`'s tile of the front state with `action` (its hash `hash`): its
    /// place in the table, or, when the table is full, its hash.
    fn index(&mut self, tiling: usize, action: usize, hash: u64) -> usize {
        let d = self.width - 2;
        let front = &self.memo[0];
        let tile = &front.coords[tiling * d..(tiling + 1) * d];
        let (tiles, width) = (&self.tiles, self.width);
        let is_tile = |&i: &u32| {
            let stored = &tiles[i as usize * width..(i as usize + 1) * width];
            // Word by word: a slice `==` on `i64`s calls `memcmp`, dearer for a few words.
            stored[0] == tiling as i64
                && stored[width - 1] == action as i64
                && stored[1..width - 1].iter().zip(tile).all(|(a, b)| a == b)
        };
        if let Some(&i) = self.table.find(hash, is_tile) {
            return i as usize;
        }
        let seen = self.tiles.len() / width;
        if seen < self.memory {
            self.tiles.push(tiling as i64);
            self.tiles.extend_from_slice(tile);
            self.tiles.push(action as i64);
            let (tiles, width) = (&self.tiles, self.width);
            self.table
                .insert_unique(hash, seen as u32, |&i| rehash(&tiles[i as usize * width..(i as usize + 1) * width]));
            return seen;
        }
        self.collisions += 1;
        // The hash of the whole tile, from its state part's (the memo's where it has it).
        let prefix = front.fnv_prefixes.get(tiling).copied().unwrap_or_else(|| fnv_prefix(tiling as i64, tile));
        let hash = fnv1a_from(prefix, std::iter::once(action as i64));
        (hash % self.memory as u64) as usize
    }

    /// The features in use (tiles seen, at most `memory`).
    pub fn features_used(&self) -> usize {
        self.tiles.len() / self.width
    }

    /// The tiles that found the table full and share an index by hash.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// The size of the weight vector the indices address.
    pub fn memory(&self) -> usize {
        self.memory
    }
}

/// The table's hash of a tile whose state part hashes to `state_hash`.
#[inline]
fn finish(state_hash: u64, action: usize) -> u64 {
    let mut hasher = FxHasher::default();
    hasher.write_u64(state_hash);
    hasher.write_usize(action);
    hasher.finish()
}

/// The table's hash of `tiling`'s tile `tile` without the action (which [`finish`] adds).
fn state_part_hash(tiling: i64, tile: &[i64]) -> u64 {
    let mut hasher = FxHasher::default();
    hasher.write_i64(tiling);
    for &c in tile {
        hasher.write_i64(c);
    }
    hasher.finish()
}

/// The table's hash of a stored tile (for the table's growth): as the lookup made it.
fn rehash(tile: &[i64]) -> u64 {
    let (action, state_part) = (tile[tile.len() - 1], &tile[..tile.len() - 1]);
    finish(state_part_hash(state_part[0], &state_part[1..]), action as usize)
}

/// The FNV-1a state of `tiling`'s tile `tile` without the action.
fn fnv_prefix(tiling: i64, tile: &[i64]) -> u64 {
    fnv1a_from(FNV_OFFSET, std::iter::once(tiling).chain(tile.iter().copied()))
}

/// FNV-1a's starting state.
const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a over the coordinates' little-endian bytes, continuing from the state `h`
/// ([`FNV_OFFSET`] for a whole tile): stable across platforms and versions.
fn fnv1a_from(mut h: u64, coords: impl Iterator<Item = i64>) -> u64 {
    for c in coords {
        for b in c.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbouring_states_share_most_tiles_and_far_ones_none() {
        let mut coder = TileCoder::new(8, vec![(0.0, 1.0)], vec![10], 1 << 12);
        let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
        coder.features(&[0.50], 0, &mut a);
        coder.features(&[0.51], 0, &mut b);
        coder.features(&[0.90], 0, &mut c);
        let shared = |x: &[usize], y: &[usize]| x.iter().zip(y).filter(|(p, q)| p == q).count();
        // A tenth of a tile apart: all but about one tiling in eight agree.
        assert!(shared(&a, &b) >= 6, "{a:?} {b:?}");
        assert_eq!(shared(&a, &c), 0);
    }

    #[test]
    fn a_full_table_hashes_into_its_memory_and_counts_it() {
        let mut coder = TileCoder::new(4, vec![(0.0, 1.0)], vec![100], 6);
        let mut out = Vec::new();
        for i in 0..50 {
            coder.features(&[f64::from(i) / 50.0], 0, &mut out);
            assert!(out.iter().all(|&k| k < 6));
        }
        assert_eq!(coder.features_used(), 6);
        assert!(coder.collisions() > 0);
    }

    #[test]
    fn a_full_tables_hash_is_fnv1a_of_the_whole_tile_whenever_the_table_filled() {
        // One dimension of 4 tiles over [0, 1), 2 tilings. The tiles of 0.8 with action 1,
        // by tiles3's formula, and their FNV-1a hashes modulo the memory.
        let x = 0.8;
        let tile = |tiling: i64| ((x * 4.0 * 2.0_f64).floor() as i64 + tiling).div_euclid(2);
        let hashed = |tiling: i64, memory: u64| {
            (fnv1a_from(FNV_OFFSET, [tiling, tile(tiling), 1].into_iter()) % memory) as usize
        };
        let mut out = Vec::new();
        // A table of 2, full before 0.8 is seen: both of its tiles hashed, from the memo's
        // hash of the state part.
        let mut full_before = TileCoder::new(2, vec![(0.0, 1.0)], vec![4], 2);
        full_before.features(&[0.1], 0, &mut out);
        assert_eq!(out, [0, 1]);
        full_before.features(&[x], 1, &mut out);
        assert_eq!(out, [hashed(0, 2), hashed(1, 2)]);
        assert_eq!(full_before.collisions(), 2);
        // A table of 3, filled by 0.8's first tile: the second hashed from the whole tile.
        let mut full_within = TileCoder::new(2, vec![(0.0, 1.0)], vec![4], 3);
        full_within.features(&[0.1], 0, &mut out);
        full_within.features(&[x], 1, &mut out);
        assert_eq!(out, [2, hashed(1, 3)]);
        assert_eq!(full_within.collisions(), 1);
    }

    #[test]
    fn tiles3s_offsets_displace_tiling_t_by_t_over_tilings_per_dimension_step() {
        // Two dimensions, two tilings, unit tiles: tiling 1 is displaced by (1, 3) / 2 tiles,
        // so the points (0.4, 0.4) and (0.6, 0.4) share tiling 0's tile but not tiling 1's.
        let mut coder = TileCoder::new(2, vec![(0.0, 1.0), (0.0, 1.0)], vec![1, 1], 64);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        coder.features(&[0.4, 0.4], 0, &mut a);
        coder.features(&[0.6, 0.4], 0, &mut b);
        assert_eq!(a[0], b[0]);
        assert_ne!(a[1], b[1]);
    }
}
