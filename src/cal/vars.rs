//! The ray variables a renderer gives the function language (Radiance's
//! func.c and rayinit.cal): the ray's direction `D`, the surface normal
//! `N` and point `P` in the object's own coordinates, distances `T` and
//! `Ts`, `Rdot`, the object's scale `S` and frame (`T`, `I`, `J`, `K`),
//! a mesh's local coordinates `Lu Lv`, the perturbed normal and colour of
//! the *func materials (`NxP`, `RdotP`, `CrP`), and the prism types'
//! direction to the target source (`DxA`).

macro_rules! ray_vars {
    ($($v:ident),* $(,)?) => {
        /// One ray variable.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum RayVar { $($v),* }

        impl RayVar {
            /// Every ray variable, in slot order.
            pub const ALL: &'static [RayVar] = &[$(RayVar::$v),*];

            /// The variable of this name.
            pub fn lookup(name: &str) -> Option<RayVar> {
                match name {
                    $(stringify!($v) => Some(RayVar::$v),)*
                    _ => None,
                }
            }

            pub fn name(self) -> &'static str {
                match self { $(RayVar::$v => stringify!($v)),* }
            }
        }
    };
}

ray_vars!(
    Dx, Dy, Dz, Nx, Ny, Nz, Px, Py, Pz, T, Ts, Rdot, S, Tx, Ty, Tz, Ix, Iy, Iz, Jx, Jy, Jz, Kx, Ky,
    Kz, Lu, Lv, NxP, NyP, NzP, RdotP, CrP, CgP, CbP, DxA, DyA, DzA,
);

/// What the renderer tells an evaluation: the ray variables and the
/// primitive's real arguments (`arg(n)`).
pub trait Host {
    fn ray(&self, v: RayVar) -> f64;
    /// The n-th (1-based) real argument, `None` past the last.
    fn arg(&self, n: usize) -> Option<f64>;
    fn nargs(&self) -> usize;
}

/// No ray and no arguments: every ray variable is 0 (for constants and
/// tests).
impl Host for () {
    fn ray(&self, _: RayVar) -> f64 {
        0.0
    }
    fn arg(&self, _: usize) -> Option<f64> {
        None
    }
    fn nargs(&self) -> usize {
        0
    }
}

/// Ray variables from a table indexed by `RayVar as usize`, and the real
/// arguments from a slice.
#[derive(Clone, Debug, PartialEq)]
pub struct RayValues<'a> {
    pub values: [f64; RayVar::ALL.len()],
    pub args: &'a [f64],
}

impl<'a> RayValues<'a> {
    pub fn new(args: &'a [f64]) -> Self {
        RayValues {
            values: [0.0; RayVar::ALL.len()],
            args,
        }
    }

    pub fn set(&mut self, v: RayVar, x: f64) -> &mut Self {
        self.values[v as usize] = x;
        self
    }
}

impl Host for RayValues<'_> {
    fn ray(&self, v: RayVar) -> f64 {
        self.values[v as usize]
    }
    fn arg(&self, n: usize) -> Option<f64> {
        n.checked_sub(1).and_then(|i| self.args.get(i)).copied()
    }
    fn nargs(&self) -> usize {
        self.args.len()
    }
}
