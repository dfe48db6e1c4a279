//! Structure-of-arrays particle storage.

/// What a particle is: free fluid, or a boundary particle whose motion is prescribed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Kind {
    /// A fluid particle, moved by the momentum equation.
    Fluid = 0,
    /// A boundary (wall, paddle, boom) particle: density by continuity (DBC), position
    /// prescribed.
    Boundary = 1,
}

/// Per-particle flag bits ([`Particles::flags`]).
pub mod flags {
    /// A boundary particle of a free-slip wall: no viscous term between it and fluid.
    pub const FREE_SLIP: u8 = 1;
    /// A fluid particle in the free-surface band of the last particle shifting
    /// ([`crate::sun2017`]); read by the tensile control ([`crate::sun2018`]).
    pub const SURFACE: u8 = 2;
}

/// Body index of boundary particles that never move ([`Particles::body`]).
pub const FIXED_BODY: u16 = 0;

/// Declares every per-particle array once: the [`Particles`] fields, [`Particles::push`]
/// (each array's value for a new particle), [`Particles::permute`] (the arrays indexed by
/// position are reordered, those indexed by id are not), [`Particles::heap_bytes`], the sort's
/// spare buffers, [`Particles::ARRAYS`] and [`Particles::for_each_array`] /
/// [`Particles::for_each_array_mut`]. A new array is one line in the invocation below.
macro_rules! particle_arrays {
    (
        by_position { $( $(#[doc = $pdoc:literal])* $p:ident : $pt:ty = |$pq:ident, $pid:ident| $pinit:expr, )* }
        by_id { $( $(#[doc = $ddoc:literal])* $d:ident : $dt:ty = |$dq:ident| $dinit:expr, )* }
    ) => {
        /// All particles, fluid and boundary, one array per field. After every neighbour sort
        /// the arrays are in cell order; `id` keeps each particle's identity (0..n, unique).
        /// The arrays are declared once (see [`Particles::ARRAYS`] for the list).
        #[derive(Clone, Debug, Default)]
        pub struct Particles {
            $( $(#[doc = $pdoc])* pub $p: Vec<$pt>, )*
            $( $(#[doc = $ddoc])* pub $d: Vec<$dt>, )*
            /// The first id the per-id arrays hold ([`Particles::by_id`]): the fluid particles
            /// built before the first boundary particle have no entries there.
            id_base: u32,
            /// Integrator state at the start of the step (x, z, vx, vz, rho).
            pub(crate) saved: [Vec<f64>; 5],
            /// Reused buffers of [`Particles::permute`] (no allocation, no page faults per
            /// sort): one per element type, passed from array to array.
            spare: Spare,
        }

        impl Particles {
            /// Every per-particle array, by field name, in declaration order.
            pub const ARRAYS: &'static [ArrayInfo] = &[
                $( ArrayInfo { name: stringify!($p), indexing: Indexing::Position }, )*
                $( ArrayInfo { name: stringify!($d), indexing: Indexing::Id }, )*
            ];

            /// Appends a particle; its id is its index at insertion; pressure is set later by
            /// the EOS. The per-id arrays take an entry from the first boundary particle on
            /// (those before it are fluid, which reads none).
            pub fn push(&mut self, q: NewParticle) {
                let id = self.x.len() as u32;
                $( { let $pq = &q; let $pid = id; self.$p.push($pinit); } )*
                if self.id_count() == self.id_base as usize && q.kind == Kind::Fluid {
                    self.id_base = id + 1;
                } else {
                    $( { let $dq = &q; self.$d.push($dinit); } )*
                }
            }

            /// Rearranges every per-position array by `order` (`new[k] = old[order[k]]`), one
            /// array after the other, each in parallel over particles; the integrator's saved
            /// state too if `with_saved` (it is stale at the start of a step, where it is about
            /// to be overwritten). One spare buffer per element type serves every array: each
            /// array is gathered into it, and its old buffer becomes the spare of the next.
            pub fn permute(&mut self, order: &[u32], with_saved: bool) {
                let Particles { $( $p, )* saved, spare, .. } = self;
                $( permute_into($p, order, SpareOf::<$pt>::spare(spare)); )*
                if with_saved {
                    for v in saved.iter_mut() {
                        permute_into(v, order, &mut spare.f64s);
                    }
                }
            }

            /// Takes the particles at the positions `keep` marks false out of every
            /// per-position array (the integrator's saved state too, where it has one entry
            /// per particle), keeping the order of the others. The per-id arrays keep every
            /// id's entry: the ids left stay valid indices into them
            /// ([`Particles::id_count`]).
            pub fn retain(&mut self, keep: &[bool]) {
                assert_eq!(keep.len(), self.len(), "one flag per particle");
                $( retain_by(&mut self.$p, keep); )*
                for v in &mut self.saved {
                    if v.len() == keep.len() {
                        retain_by(v, keep);
                    }
                }
            }

            /// Heap bytes held by the particle arrays, the integrator's saved state and the
            /// sort's spare buffers.
            pub fn heap_bytes(&self) -> usize {
                let mut n = 0;
                $( n += bytes(&self.$p); )*
                $( n += bytes(&self.$d); )*
                n + self.saved.iter().map(bytes).sum::<usize>() + self.spare.heap_bytes()
            }

            /// Calls `f(name, indexing, array)` for every per-particle array, in the order of
            /// [`Particles::ARRAYS`]: the hook for writers of checkpoints and VTU files, which
            /// then need no list of their own.
            pub fn for_each_array<'a, F: FnMut(&'static str, Indexing, Array<'a>)>(&'a self, mut f: F) {
                $( f(stringify!($p), Indexing::Position, (&self.$p[..]).into()); )*
                $( f(stringify!($d), Indexing::Id, (&self.$d[..]).into()); )*
            }

            /// [`Particles::for_each_array`] with mutable arrays (for readers of checkpoints:
            /// resize or overwrite each array by name).
            pub fn for_each_array_mut<F: FnMut(&'static str, Indexing, ArrayMut<'_>)>(
                &mut self,
                mut f: F,
            ) {
                $( f(stringify!($p), Indexing::Position, (&mut self.$p).into()); )*
                $( f(stringify!($d), Indexing::Id, (&mut self.$d).into()); )*
            }
        }
    };
}

particle_arrays! {
    by_position {
        /// Position x (m).
        x: f64 = |q, _id| q.x,
        /// Position z (m), vertical, up.
        z: f64 = |q, _id| q.z,
        /// Velocity x (m/s).
        vx: f64 = |q, _id| q.vx,
        /// Velocity z (m/s).
        vz: f64 = |q, _id| q.vz,
        /// Density (kg/m³).
        rho: f64 = |q, _id| q.rho,
        /// Pressure (Pa), from the equation of state.
        p: f64 = |_q, _id| 0.0,
        /// Mass per unit depth (kg/m).
        mass: f64 = |q, _id| q.mass,
        /// Phase index into the case's phase list (boundary particles: 0, the water phase).
        phase: u8 = |q, _id| q.phase,
        /// Fluid or boundary.
        kind: Kind = |q, _id| q.kind,
        /// Bits of [`flags`].
        flags: u8 = |q, _id| q.flags,
        /// Rigid body that moves a boundary particle ([`FIXED_BODY`] for fixed walls; fluid: 0).
        body: u16 = |q, _id| q.body,
        /// Stable identity 0..n.
        id: u32 = |_q, id| id,
    }
    by_id {
        /// Reference position x of a boundary particle in its body's frame (m). Indexed by
        /// particle id, not by position: it is not permuted by the sort.
        x0: f64 = |q| q.x,
        /// Reference position z (m), indexed by id.
        z0: f64 = |q| q.z,
        /// Wall normal x at a boundary particle (into the fluid), for repulsive walls; indexed
        /// by id.
        nx: f64 = |q| q.normal.0,
        /// Wall normal z, indexed by id.
        nz: f64 = |q| q.normal.1,
        /// From a boundary particle to its ghost node, x, in its body's frame (m): where the
        /// modified dynamic boundary condition samples the fluid ([`crate::english2021`]);
        /// indexed by id.
        gx: f64 = |q| q.ghost.0,
        /// The same, z (m), indexed by id.
        gz: f64 = |q| q.ghost.1,
    }
}

/// How a per-particle array is indexed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Indexing {
    /// By position: reordered by every sort ([`Particles::permute`]).
    Position,
    /// By particle id: never reordered.
    Id,
}

/// One entry of [`Particles::ARRAYS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArrayInfo {
    /// The field's name (`"x"`, `"rho"`, ...).
    pub name: &'static str,
    /// Its indexing.
    pub indexing: Indexing,
}

/// A per-particle array, typed, as [`Particles::for_each_array`] hands it out.
#[derive(Clone, Copy, Debug)]
pub enum Array<'a> {
    /// f64 values.
    F64(&'a [f64]),
    /// u8 values (phase, flags).
    U8(&'a [u8]),
    /// u16 values (body).
    U16(&'a [u16]),
    /// u32 values (id).
    U32(&'a [u32]),
    /// Fluid or boundary.
    Kind(&'a [Kind]),
}

impl Array<'_> {
    /// The number of values.
    pub fn len(&self) -> usize {
        match self {
            Array::F64(v) => v.len(),
            Array::U8(v) => v.len(),
            Array::U16(v) => v.len(),
            Array::U32(v) => v.len(),
            Array::Kind(v) => v.len(),
        }
    }

    /// Whether the array is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A mutable per-particle array ([`Particles::for_each_array_mut`]).
#[derive(Debug)]
pub enum ArrayMut<'a> {
    /// f64 values.
    F64(&'a mut Vec<f64>),
    /// u8 values (phase, flags).
    U8(&'a mut Vec<u8>),
    /// u16 values (body).
    U16(&'a mut Vec<u16>),
    /// u32 values (id).
    U32(&'a mut Vec<u32>),
    /// Fluid or boundary.
    Kind(&'a mut Vec<Kind>),
}

macro_rules! array_from {
    ($($t:ty => $v:ident),*) => {$(
        impl<'a> From<&'a [$t]> for Array<'a> {
            fn from(s: &'a [$t]) -> Self {
                Array::$v(s)
            }
        }
        impl<'a> From<&'a mut Vec<$t>> for ArrayMut<'a> {
            fn from(s: &'a mut Vec<$t>) -> Self {
                ArrayMut::$v(s)
            }
        }
    )*};
}
array_from!(f64 => F64, u8 => U8, u16 => U16, u32 => U32, Kind => Kind);

/// One array's permutation, boxed so that arrays of every type go through one parallel
/// iterator.
/// The sort's spare buffers, one per element type of the permuted arrays
/// ([`Particles::permute`]): with one spare per array they had cost as much memory again as
/// the arrays themselves.
#[derive(Clone, Debug, Default)]
struct Spare {
    f64s: Vec<f64>,
    u8s: Vec<u8>,
    u16s: Vec<u16>,
    u32s: Vec<u32>,
    kinds: Vec<Kind>,
}

impl Spare {
    fn heap_bytes(&self) -> usize {
        bytes(&self.f64s)
            + bytes(&self.u8s)
            + bytes(&self.u16s)
            + bytes(&self.u32s)
            + bytes(&self.kinds)
    }
}

/// The spare buffer of element type `T`.
trait SpareOf<T> {
    fn spare(&mut self) -> &mut Vec<T>;
}

macro_rules! spare_of {
    ($($t:ty => $f:ident),*) => {$(
        impl SpareOf<$t> for Spare {
            fn spare(&mut self) -> &mut Vec<$t> {
                &mut self.$f
            }
        }
    )*};
}

spare_of!(f64 => f64s, u8 => u8s, u16 => u16s, u32 => u32s, Kind => kinds);

/// Gathers `v` by `order` into `spare` in parallel and swaps the two, if `v` has one entry
/// per particle (the saved state may be empty).
fn permute_into<T: Copy + Send + Sync>(v: &mut Vec<T>, order: &[u32], spare: &mut Vec<T>) {
    use rayon::prelude::*;
    if v.len() != order.len() {
        return;
    }
    const CHUNK: usize = 4096;
    let Some(&first) = v.first() else { return };
    // In steady state the spare is the previous array's buffer, already of this length.
    spare.resize(order.len(), first);
    let src = &v[..];
    spare
        .par_chunks_mut(CHUNK)
        .zip(order.par_chunks(CHUNK))
        .for_each(|(out, ks)| {
            for (o, &k) in out.iter_mut().zip(ks) {
                *o = src[k as usize];
            }
        });
    std::mem::swap(v, spare);
}

/// Keeps `v[i]` where `keep[i]`.
fn retain_by<T>(v: &mut Vec<T>, keep: &[bool]) {
    let mut k = keep.iter();
    v.retain(|_| *k.next().unwrap_or(&true));
}

fn bytes<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}

/// One particle's initial values, for building a [`Particles`] set.
#[derive(Clone, Copy, Debug)]
pub struct NewParticle {
    /// Position (m).
    pub x: f64,
    /// Position (m).
    pub z: f64,
    /// Velocity (m/s).
    pub vx: f64,
    /// Velocity (m/s).
    pub vz: f64,
    /// Density (kg/m³).
    pub rho: f64,
    /// Mass (kg/m).
    pub mass: f64,
    /// Phase index.
    pub phase: u8,
    /// Fluid or boundary.
    pub kind: Kind,
    /// Flag bits.
    pub flags: u8,
    /// Body index.
    pub body: u16,
    /// Wall normal (into the fluid), zero for fluid.
    pub normal: (f64, f64),
    /// From a boundary particle to its ghost node (m), its mirror image through the wall
    /// ([`crate::english2021`]); zero for fluid.
    pub ghost: (f64, f64),
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The number of particle ids (the particles the set was built with, those taken out by
    /// [`Particles::retain`] included): every `id` is below it. The per-id arrays hold the
    /// ids from [`Particles::id_base`] to it.
    pub fn id_count(&self) -> usize {
        self.id_base as usize + self.x0.len()
    }

    /// The first id the per-id arrays hold (the fluid particles built before the first
    /// boundary particle have no entries: only boundary particles read them).
    pub fn id_base(&self) -> u32 {
        self.id_base
    }

    /// Sets [`Particles::id_base`], for a reader that fills the per-id arrays itself
    /// ([`Particles::for_each_array_mut`]).
    pub fn set_id_base(&mut self, base: u32) {
        self.id_base = base;
    }

    /// The index into the per-id arrays (`x0`, `z0`, `nx`, `nz`, `gx`, `gz`) of the particle
    /// of id `id`, which must be at least [`Particles::id_base`] (a boundary particle's is).
    #[inline(always)]
    pub fn by_id(&self, id: u32) -> usize {
        (id - self.id_base) as usize
    }

    /// Number of fluid particles.
    pub fn n_fluid(&self) -> usize {
        self.kind.iter().filter(|&&k| k == Kind::Fluid).count()
    }

    /// The evolving state of particle `i` by name (position, velocity, density, pressure), in
    /// the order a message about its first non-finite value names them.
    pub fn state_of(&self, i: usize) -> [(&'static str, f64); 6] {
        [
            ("x", self.x[i]),
            ("z", self.z[i]),
            ("vx", self.vx[i]),
            ("vz", self.vz[i]),
            ("rho", self.rho[i]),
            ("p", self.p[i]),
        ]
    }

    /// The first quantity of particle `i`'s [`Particles::state_of`] that is not finite.
    pub fn first_non_finite(&self, i: usize) -> Option<(&'static str, f64)> {
        self.state_of(i).into_iter().find(|(_, v)| !v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn particle(x: f64) -> NewParticle {
        NewParticle {
            x,
            z: -x,
            vx: 1.0,
            vz: 2.0,
            rho: 1000.0 + x,
            mass: 0.1,
            phase: 1,
            kind: Kind::Boundary,
            flags: flags::FREE_SLIP,
            body: 3,
            normal: (0.0, 1.0),
            ghost: (0.0, 0.0),
        }
    }

    #[test]
    fn permute_moves_position_arrays_only() {
        let mut ps = Particles::default();
        for k in 0..4 {
            ps.push(particle(k as f64));
        }
        ps.permute(&[2, 0, 3, 1], false);
        assert_eq!(ps.x, [2.0, 0.0, 3.0, 1.0]);
        assert_eq!(ps.rho, [1002.0, 1000.0, 1003.0, 1001.0]);
        assert_eq!(ps.id, [2, 0, 3, 1]);
        assert_eq!(ps.x0, [0.0, 1.0, 2.0, 3.0]);
        assert!(ps.heap_bytes() >= 4 * (12 * 8 + 2 + 1 + 2 + 4));
    }

    #[test]
    fn the_per_id_arrays_start_at_the_first_boundary_particle() {
        let mut ps = Particles::default();
        let fluid = |x| NewParticle {
            kind: Kind::Fluid,
            ..particle(x)
        };
        for k in 0..3 {
            ps.push(fluid(k as f64));
        }
        assert_eq!((ps.id_base(), ps.id_count()), (3, 3));
        assert!(ps.x0.is_empty());
        ps.push(particle(3.0));
        ps.push(fluid(4.0));
        ps.push(particle(5.0));
        assert_eq!((ps.id_base(), ps.id_count(), ps.len()), (3, 6, 6));
        assert_eq!(ps.x0, [3.0, 4.0, 5.0]);
        assert_eq!(ps.z0[ps.by_id(5)], -5.0);
        assert_eq!(ps.nz[ps.by_id(3)], 1.0);
    }

    #[test]
    fn retain_takes_particles_out_of_the_position_arrays_only() {
        let mut ps = Particles::default();
        for k in 0..5 {
            ps.push(particle(k as f64));
        }
        ps.permute(&[4, 3, 2, 1, 0], false);
        ps.saved[0] = ps.x.clone();
        ps.retain(&[true, false, true, true, false]);
        assert_eq!(ps.len(), 3);
        assert_eq!(ps.x, [4.0, 2.0, 1.0]);
        assert_eq!(ps.id, [4, 2, 1]);
        assert_eq!(ps.rho, [1004.0, 1002.0, 1001.0]);
        assert_eq!(ps.saved[0], [4.0, 2.0, 1.0]);
        // by id: every id's entry is kept
        assert_eq!(ps.id_count(), 5);
        assert_eq!(ps.x0, [0.0, 1.0, 2.0, 3.0, 4.0]);
        // a sort after it works on the particles left
        ps.permute(&[2, 1, 0], true);
        assert_eq!(ps.id, [1, 2, 4]);
        assert_eq!(ps.saved[0], [1.0, 2.0, 4.0]);
    }

    #[test]
    fn every_array_is_listed_once_with_its_length() {
        let mut ps = Particles::default();
        ps.push(particle(0.5));
        let mut seen = Vec::new();
        ps.for_each_array(|name, ix, a| {
            assert_eq!(a.len(), 1, "{name}");
            seen.push(ArrayInfo { name, indexing: ix });
        });
        assert_eq!(seen, Particles::ARRAYS);
        assert_eq!(seen.len(), 18);
        let mut f64s = 0;
        ps.for_each_array(|_, _, a| {
            if let Array::F64(v) = a {
                f64s += v.len()
            }
        });
        assert_eq!(f64s, 13);
        ps.for_each_array_mut(|name, _, a| {
            if let (ArrayMut::F64(v), "rho") = (a, name) {
                v[0] = 7.0;
            }
        });
        assert_eq!(ps.rho, [7.0]);
    }
}
