//! The cost model: GPU milliseconds a configuration of one object adds to a frame, from
//! the slopes `shade bench scaling` fits (triangles, pixels, lights) and two shading
//! factors from the accuracy study.
//!
//! ```text
//! cost = (t_tri + t_tri_light · lights) · triangles + (t_px + t_px_light · lights) · pixels
//!          + t_px_shadow · shadows · pixels
//!   ray-cast: t_tri · 12 + f_ray · (t_px + t_px_light · lights) · proxy pixels + t_ray_list · lists
//!             + t_ray_shadow · shadows · pixels
//!   Gouraud:  t_tri · triangles + t_px · pixels + t_vertex_light · vertices · lights + t_gouraud_list · lists
//!   per-pixel meshes add t_mesh_list · lists
//! ```
//!
//! with `pixels` the object's projected area (ray-cast, its proxy cube's: on average a
//! quarter of its surface, `6 (2r)²/4 = 6r²` for the disc's `πr²`, by Cauchy's formula), and
//! `lists` the light lists the object's shader loops over (spot lights; point lights where any
//! has a range). On lavapipe a list's loop costs a Gouraud or ray-cast object about a
//! millisecond whatever its size and however many lights it holds — one spot, two, or one
//! whose cone misses every object cost the same — a per-pixel mesh a seventh of that (`shade
//! bench budget --calibrate` measures it: three spheres with one spot against none). Where a
//! Gouraud or ray-cast object's list drops only exact zeros the plan reads the whole arrays
//! instead ([`crate::plan::lights::reads_arrays`]) and `lists` is 0 for it: measured on lavapipe
//! (2 shared cores), 1.9–2.2 → 0.00 ms per list Gouraud, 2.9–3.0 → 0.05–0.09 ms ray-cast.
//!
//! `shadows` are the shadowed lights reaching the object: each adds a map lookup (the normal
//! offset, the view's two matrix products, a 2 × 2 bilinear comparison) at every covered pixel
//! — a ray-cast sphere's at the pixels its ray hits, not its proxy's. On lavapipe a lookup costs
//! as much as some 15 lights' evaluations (`shade bench budget --calibrate`, a sphere filling
//! half the frame at 320×240 and 640×480, three runs: 25–33 ms/Mpx per shadowed light on a
//! flat mesh, 30–46 per-pixel, 21–36 ray-cast, against 1.9 per light). A Gouraud object looks
//! its maps up at its vertices, which measured nothing per pixel (−22 … −7 ms/Mpx, noise
//! about 0): not in the model. The map's own pass (its casters' triangles, 1.3–3.6 ms a frame
//! for a 4 096-triangle sphere into 256²) is the same for every candidate of a receiver.

use crate::scene::Shading;

/// Milliseconds per unit of work on one adapter. As a file (`--cost-model FILE`, TOML, what
/// `shade bench scaling --write-cost-model FILE` writes): these fields, each optional (a missing
/// one keeps lavapipe's [`Default`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostModel {
    /// Per thousand triangles, trivially shaded (the triangle sweep's floor slope).
    pub ms_per_ktri: f64,
    /// Per thousand triangles per light: the lit fragment work small triangles add (a SIMD
    /// quad shades partly covered pixels too) — the triangle sweep's lit slope over its floor's,
    /// per light.
    pub ms_per_ktri_light: f64,
    /// Per megapixel, trivially shaded (the resolution sweep's floor slope).
    pub ms_per_mpx: f64,
    /// Per megapixel per light evaluated (the resolution sweep's lit slope over its floor's,
    /// per light).
    pub ms_per_mpx_light: f64,
    /// A ray-cast fragment's cost over a mesh fragment's (the intersection and depth write;
    /// `shade bench accuracy`: ray-cast sphere against the 8-segment mesh).
    pub raycast_factor: f64,
    /// Per thousand vertices per light, lit in the vertex shader (Gouraud).
    pub ms_per_kvertex_light: f64,
    /// Per light list per per-pixel (flat or Phong) mesh object (see the module's text).
    pub mesh_ms_per_list: f64,
    /// Per light list per Gouraud object (see the module's text).
    pub gouraud_ms_per_list: f64,
    /// Per light list per ray-cast object (see the module's text).
    pub raycast_ms_per_list: f64,
    /// Per megapixel per shadowed light, a per-pixel (flat or Phong) mesh's map lookups.
    pub ms_per_mpx_shadow: f64,
    /// Per megapixel (of the sphere's disc) per shadowed light, a ray-cast sphere's map lookups.
    pub raycast_ms_per_mpx_shadow: f64,
    /// f16 reflectance's per-light cost over f32's (1: no faster, f16 is never chosen;
    /// `shade bench accuracy` on lavapipe: 12.6 against 7.5 ms).
    pub half_factor: f64,
}

impl Default for CostModel {
    /// [`CostModel::fitted`] to `shade bench scaling --quick` on lavapipe (llvmpipe, LLVM 15,
    /// 2 cores): triangles 0.123 ms/k trivially shaded and 0.171 lit with 8 lights, pixels
    /// 5.8 ms/Mpx trivially shaded and 20.7 lit with 8 lights; the ray-cast factor from
    /// `shade bench accuracy` on the same machine; the light lists' from `shade bench budget
    /// --calibrate` (0.15 per-pixel, 0.9 Gouraud, 1.2 ray-cast ms), the shadows' from its
    /// shadowed light (three runs: meshes 25–46 ms/Mpx, ray-cast 21–36).
    fn default() -> Self {
        Self {
            ms_per_ktri: 0.123,
            ms_per_ktri_light: 0.006,
            ms_per_mpx: 5.8,
            ms_per_mpx_light: 1.86,
            raycast_factor: 1.4,
            ms_per_kvertex_light: 0.006,
            mesh_ms_per_list: 0.15,
            gouraud_ms_per_list: 0.9,
            raycast_ms_per_list: 1.2,
            ms_per_mpx_shadow: 33.0,
            raycast_ms_per_mpx_shadow: 27.0,
            half_factor: 1.0,
        }
    }
}

impl CostModel {
    /// The model in `path` (TOML, see [`CostModel`]): every field finite and ≥ 0, f16's factor > 0.
    pub fn load(path: impl AsRef<std::path::Path>) -> crate::Result<Self> {
        let path = path.as_ref();
        let text =
            std::fs::read_to_string(path).map_err(|source| crate::Error::Io { path: path.to_owned(), source })?;
        let file = path.display().to_string();
        let model: Self = crate::scene::parse_toml(&text, &file)?;
        let errors = model.check();
        if errors.is_empty() { Ok(model) } else { Err(crate::Error::InvalidFile { file, errors }) }
    }

    /// The model as TOML ([`CostModel::load`] reads it back).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// What is out of range: negative, infinite or NaN costs, a non-positive f16 factor.
    pub fn check(&self) -> Vec<crate::FieldError> {
        let fields = [
            ("ms_per_ktri", self.ms_per_ktri),
            ("ms_per_ktri_light", self.ms_per_ktri_light),
            ("ms_per_mpx", self.ms_per_mpx),
            ("ms_per_mpx_light", self.ms_per_mpx_light),
            ("raycast_factor", self.raycast_factor),
            ("ms_per_kvertex_light", self.ms_per_kvertex_light),
            ("mesh_ms_per_list", self.mesh_ms_per_list),
            ("gouraud_ms_per_list", self.gouraud_ms_per_list),
            ("raycast_ms_per_list", self.raycast_ms_per_list),
            ("ms_per_mpx_shadow", self.ms_per_mpx_shadow),
            ("raycast_ms_per_mpx_shadow", self.raycast_ms_per_mpx_shadow),
        ];
        let mut errors: Vec<crate::FieldError> = fields
            .iter()
            .filter(|(_, v)| !(v.is_finite() && *v >= 0.0))
            .map(|(name, v)| crate::FieldError::new(*name, format!("{v} is out of range [0, ∞)")))
            .collect();
        if !(self.half_factor.is_finite() && self.half_factor > 0.0) {
            errors.push(crate::FieldError::new("half_factor", format!("{} is out of range (0, ∞)", self.half_factor)));
        }
        errors
    }

    /// The model from `shade bench scaling`'s sweeps, each as `(lit slope, floor slope)`:
    /// the triangle sweep's per thousand triangles and the resolution sweep's per megapixel,
    /// both with `lights` lights; the shading factors are kept.
    pub fn fitted(&self, triangles: (f64, f64), pixels: (f64, f64), lights: f64) -> Self {
        let per_light = |(lit, floor): (f64, f64)| ((lit - floor) / lights.max(1.0)).max(0.0);
        Self {
            ms_per_ktri: triangles.1.max(0.0),
            ms_per_ktri_light: per_light(triangles),
            ms_per_mpx: pixels.1.max(0.0),
            ms_per_mpx_light: per_light(pixels),
            ..*self
        }
    }

    /// The cost of drawing `triangles` (with `vertices`) over `pixels` with `lights`
    /// evaluated per fragment (or per vertex), `lists` light lists looped over and `shadows`
    /// of the lights shadowed, shaded `shading`.
    pub fn object_ms(
        &self,
        shading: Shading,
        (triangles, vertices): (f64, f64),
        pixels: f64,
        (lights, lists, shadows): (f64, f64, f64),
    ) -> f64 {
        let (ktri, mpx) = (triangles / 1e3, pixels / 1e6);
        let lit = |mpx: f64| mpx * (self.ms_per_mpx + self.ms_per_mpx_light * lights);
        match shading {
            Shading::Raycast => {
                // The proxy cube covers 6/π of the disc on average (Cauchy: a quarter of its surface).
                let proxy = mpx * 6.0 / std::f64::consts::PI;
                self.ms_per_ktri * ktri
                    + self.raycast_factor * lit(proxy)
                    + self.raycast_ms_per_list * lists
                    + self.raycast_ms_per_mpx_shadow * shadows * mpx
            }
            Shading::Gouraud => {
                let per_vertex = self.ms_per_kvertex_light * vertices / 1e3 * lights;
                self.ms_per_ktri * ktri + mpx * self.ms_per_mpx + per_vertex + self.gouraud_ms_per_list * lists
            }
            Shading::Flat | Shading::Phong => {
                let per_triangle = (self.ms_per_ktri + self.ms_per_ktri_light * lights) * ktri;
                per_triangle + lit(mpx) + self.mesh_ms_per_list * lists + self.ms_per_mpx_shadow * shadows * mpx
            }
        }
    }
}
