//! A scene: shapes under a BVH, their materials and emission, lights, a camera and the integrator.
//! Built with [`SceneBuilder`]; this crate reads no scene files (see `crates/scene`). Rendered through
//! [`crate::render::RenderJob`].

use crate::Color;
use crate::accel::Geometry;
use crate::bsdf::Bsdf;
use crate::camera::Camera;
use crate::core::{Ray, SurfaceHit};
use crate::error::RenderError;
use crate::integrator::Integrator;
use crate::light::Light;
use crate::render::RenderSettings;
use crate::shape::Shape;

/// A scene ready to render.
#[derive(Debug)]
pub struct Scene {
    /// Name, used for the default output file `<name>.png`.
    pub name: String,
    geometry: Geometry,
    materials: Vec<Bsdf>,
    shape_material: Vec<u32>,
    shape_light: Vec<Option<u32>>,
    lights: Vec<Light>,
    environment: Vec<u32>,
    /// The camera.
    pub camera: Camera,
    /// The integrator and its parameters.
    pub integrator: Integrator,
    /// Default render settings (spp, seed, filter) that a caller may override.
    pub settings: RenderSettings,
    /// Things worth telling the user that did not stop the build (e.g. skipped degenerate triangles).
    pub warnings: Vec<String>,
}

/// Builds a [`Scene`], validating every part.
#[derive(Debug)]
pub struct SceneBuilder {
    name: String,
    shapes: Vec<Shape>,
    materials: Vec<Bsdf>,
    shape_material: Vec<u32>,
    shape_light: Vec<Option<u32>>,
    lights: Vec<Light>,
    camera: Option<Camera>,
    integrator: Integrator,
    settings: RenderSettings,
}

impl SceneBuilder {
    /// An empty scene called `name`, with the path integrator and default settings.
    pub fn new(name: impl Into<String>) -> Self {
        SceneBuilder {
            name: name.into(),
            shapes: Vec::new(),
            materials: Vec::new(),
            shape_material: Vec::new(),
            shape_light: Vec::new(),
            lights: Vec::new(),
            camera: None,
            integrator: Integrator::default(),
            settings: RenderSettings::default(),
        }
    }

    /// Adds a material (a BSDF), returning its id.
    pub fn material(&mut self, m: Bsdf) -> Result<u32, RenderError> {
        validate_material(&m)?;
        self.materials.push(m);
        Ok(self.materials.len() as u32 - 1)
    }

    /// Adds a shape with a material id, returning the shape's id.
    pub fn shape(&mut self, shape: Shape, material: u32) -> Result<u32, RenderError> {
        if material as usize >= self.materials.len() {
            return Err(RenderError::invalid(
                "material id",
                material,
                format!("one of the {} materials added", self.materials.len()),
            ));
        }
        self.shapes.push(shape);
        self.shape_material.push(material);
        self.shape_light.push(None);
        Ok(self.shapes.len() as u32 - 1)
    }

    /// Adds a shape that also emits `radiance` from its front side (an area light).
    pub fn emitter(
        &mut self,
        shape: Shape,
        material: u32,
        radiance: Color,
    ) -> Result<u32, RenderError> {
        check_color("area radiance", radiance)?;
        let id = self.shape(shape, material)?;
        self.lights.push(Light::Area {
            shape: id,
            radiance,
        });
        self.shape_light[id as usize] = Some(self.lights.len() as u32 - 1);
        Ok(id)
    }

    /// Adds a point, directional or environment light (use [`SceneBuilder::emitter`] for area lights).
    pub fn light(&mut self, light: Light) -> Result<(), RenderError> {
        match &light {
            Light::Area { .. } => {
                return Err(RenderError::invalid(
                    "light",
                    "an area light",
                    "SceneBuilder::emitter for area lights",
                ));
            }
            Light::Point {
                position,
                intensity,
            } => {
                check_color("point intensity", *intensity)?;
                if !position.is_finite() {
                    return Err(RenderError::invalid("point position", position, "finite"));
                }
            }
            Light::Directional {
                direction,
                irradiance,
            } => {
                check_color("directional irradiance", *irradiance)?;
                if !(direction.is_finite() && direction.length() > 0.0) {
                    return Err(RenderError::invalid(
                        "light direction",
                        direction,
                        "a non-zero vector",
                    ));
                }
            }
            Light::Constant { radiance } => check_color("constant radiance", *radiance)?,
            Light::EnvMap(_) => {}
            // Validated by `Spot::new`.
            Light::Spot(_) => {}
        }
        let light = match light {
            Light::Directional {
                direction,
                irradiance,
            } => Light::Directional {
                direction: direction.normalize(),
                irradiance,
            },
            l => l,
        };
        self.lights.push(light);
        Ok(())
    }

    /// Sets the camera.
    pub fn camera(&mut self, camera: Camera) -> &mut Self {
        self.camera = Some(camera);
        self
    }

    /// Sets the integrator.
    pub fn integrator(&mut self, integrator: Integrator) -> &mut Self {
        self.integrator = integrator;
        self
    }

    /// Sets the default render settings.
    pub fn settings(&mut self, settings: RenderSettings) -> &mut Self {
        self.settings = settings;
        self
    }

    /// Builds the BVH and finishes the scene.
    pub fn build(self) -> Result<Scene, RenderError> {
        let camera = self
            .camera
            .ok_or_else(|| RenderError::invalid("scene", "no camera", "a camera"))?;
        let environment = self
            .lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.is_environment())
            .map(|(i, _)| i as u32)
            .collect();
        let warnings = self
            .shapes
            .iter()
            .enumerate()
            .filter(|(_, s)| s.degenerate_triangles() > 0)
            .map(|(i, s)| {
                format!(
                    "shape {i}: skipped {} degenerate (zero-area) triangles",
                    s.degenerate_triangles()
                )
            })
            .collect();
        Ok(Scene {
            name: self.name,
            warnings,
            geometry: Geometry::new(self.shapes)?,
            materials: self.materials,
            shape_material: self.shape_material,
            shape_light: self.shape_light,
            lights: self.lights,
            environment,
            camera,
            integrator: self.integrator,
            settings: self.settings,
        })
    }
}

fn check_color(what: &str, c: Color) -> Result<(), RenderError> {
    if c.is_finite() && c.min_element() >= 0.0 {
        Ok(())
    } else {
        Err(RenderError::invalid(what, c, "finite values ≥ 0"))
    }
}

fn check_ior(what: &str, v: f32) -> Result<(), RenderError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(RenderError::invalid(
            what,
            v,
            "a finite index of refraction > 0",
        ))
    }
}

fn validate_material(m: &Bsdf) -> Result<(), RenderError> {
    match m {
        Bsdf::Diffuse(_) => Ok(()),
        Bsdf::Conductor(c) => {
            if let Some((eta, k)) = c.index {
                check_color("conductor eta", eta)?;
                check_color("conductor k", k)?;
                if eta.min_element() <= 0.0 && k.min_element() <= 0.0 {
                    return Err(RenderError::invalid(
                        "conductor eta/k",
                        eta,
                        "eta > 0 or k > 0",
                    ));
                }
            }
            check_color("specular_reflectance", c.specular_reflectance)
        }
        Bsdf::Dielectric(d) => {
            check_ior("int_ior", d.int_ior)?;
            check_ior("ext_ior", d.ext_ior)?;
            check_color("specular_reflectance", d.specular_reflectance)?;
            check_color("specular_transmittance", d.specular_transmittance)
        }
        Bsdf::ThinDielectric(d) => {
            check_ior("int_ior", d.int_ior)?;
            check_ior("ext_ior", d.ext_ior)
        }
        Bsdf::TwoSided(t) => {
            validate_material(&t.front)?;
            validate_material(&t.back)
        }
    }
}

impl Scene {
    /// The closest hit along `ray` before `t_max`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<SurfaceHit> {
        self.geometry.intersect(ray, t_max)
    }

    /// Whether anything blocks `ray` before `t_max`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.geometry.occluded(ray, t_max)
    }

    /// The geometry (shapes and BVH).
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The BSDF of the shape that was hit.
    #[inline]
    pub fn bsdf(&self, hit: &SurfaceHit) -> &Bsdf {
        &self.materials[self.shape_material[hit.shape as usize] as usize]
    }

    /// The area light of the shape that was hit, with its id, if it emits.
    #[inline]
    pub fn area_light(&self, hit: &SurfaceHit) -> Option<(u32, &Light)> {
        self.shape_light[hit.shape as usize].map(|i| (i, &self.lights[i as usize]))
    }

    /// All lights.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// The environment lights (constant, envmap) an escaping ray sees.
    pub fn environment(&self) -> impl Iterator<Item = &Light> {
        self.environment.iter().map(|&i| &self.lights[i as usize])
    }
}
