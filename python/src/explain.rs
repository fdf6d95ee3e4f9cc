//! `snell.explain`: one pixel sample's ray tree (`snell_render::explain`) as nested dicts whose keys
//! are those of `snell explain --format json` (docs/explain.md); `snell/_explain.py` turns them
//! into dataclasses.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use snell_render::Color;
use snell_render::explain::{Event, Node, explain as explain_sample};
use snell_render::integrator::IntegratorKind;
use snell_render::render::{Overrides, RenderJob};

use crate::errors::render_error;
use crate::render::PyScene;

fn v3(c: Color) -> [f32; 3] {
    c.to_array()
}

fn node<'py>(py: Python<'py>, n: &Node, next_id: &mut usize) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("id", *next_id)?;
    *next_id += 1;
    d.set_item("depth", n.depth)?;
    let branch = match n.branch {
        None => None,
        Some(b) => {
            let bd = PyDict::new(py);
            bd.set_item("lobe", b.lobe)?;
            bd.set_item("weight", v3(b.weight))?;
            bd.set_item("pdf", b.pdf)?;
            bd.set_item("direction", v3(b.direction))?;
            Some(bd)
        }
    };
    d.set_item("branch", branch)?;
    match &n.event {
        Event::Hit(h) => {
            d.set_item("event", "hit")?;
            let hd = PyDict::new(py);
            hd.set_item("shape", h.shape)?;
            hd.set_item("label", &h.label)?;
            hd.set_item("material", h.material)?;
            hd.set_item("point", v3(h.point))?;
            hd.set_item("normal", v3(h.normal))?;
            hd.set_item("side", h.side.name())?;
            hd.set_item("t", h.t)?;
            let interface = match &h.interface {
                None => None,
                Some(i) => {
                    let id = PyDict::new(py);
                    id.set_item("eta1", i.eta1)?;
                    id.set_item("eta2", i.eta2)?;
                    id.set_item("theta_i_deg", i.theta_i.to_degrees())?;
                    id.set_item("theta_t_deg", i.theta_t.map(f32::to_degrees))?;
                    id.set_item("tir", i.tir)?;
                    id.set_item("theta_c_deg", i.theta_c.map(f32::to_degrees))?;
                    id.set_item("r_s", i.r_s)?;
                    id.set_item("r_p", i.r_p)?;
                    id.set_item("r", i.r)?;
                    id.set_item("t", i.t)?;
                    id.set_item("schlick", i.schlick)?;
                    id.set_item("schlick2", i.schlick2)?;
                    id.set_item("model", i.model.name())?;
                    id.set_item("used", i.used)?;
                    Some(id)
                }
            };
            hd.set_item("interface", interface)?;
            hd.set_item("media", h.media.clone())?;
            d.set_item("hit", hd)?;
        }
        Event::Miss { direction } => {
            d.set_item("event", "miss")?;
            d.set_item("direction", v3(*direction))?;
        }
    }
    d.set_item("throughput", v3(n.throughput))?;
    d.set_item("emitted", v3(n.emitted))?;
    d.set_item("emission_mis", n.emission_mis)?;
    d.set_item("direct", v3(n.direct))?;
    let nee = match &n.nee {
        None => None,
        Some(e) => {
            let ed = PyDict::new(py);
            ed.set_item("light", e.light)?;
            ed.set_item("wi", v3(e.wi))?;
            ed.set_item("f", v3(e.f))?;
            ed.set_item("li", v3(e.li))?;
            ed.set_item("light_pdf", e.light_pdf)?;
            ed.set_item("bsdf_pdf", e.bsdf_pdf)?;
            ed.set_item("mis", e.mis)?;
            ed.set_item("occluded", e.occluded)?;
            ed.set_item("contribution", v3(e.contribution()))?;
            Some(ed)
        }
    };
    d.set_item("nee", nee)?;
    let roulette = match n.roulette {
        None => None,
        Some((q, survived)) => {
            let rd = PyDict::new(py);
            rd.set_item("q", q)?;
            rd.set_item("survived", survived)?;
            Some(rd)
        }
    };
    d.set_item("roulette", roulette)?;
    d.set_item("added", v3(n.added))?;
    let children = PyList::empty(py);
    for c in &n.children {
        children.append(node(py, c, next_id)?)?;
    }
    d.set_item("children", children)?;
    Ok(d)
}

/// Traces sample `sample` of pixel (`x`, `y`) as `render` does and returns the tree as dicts.
#[pyfunction]
#[pyo3(signature = (scene, x, y, sample=0, seed=None, integrator=None, max_depth=None))]
#[allow(clippy::too_many_arguments)]
fn explain<'py>(
    py: Python<'py>,
    scene: PyRef<'py, PyScene>,
    x: u32,
    y: u32,
    sample: u32,
    seed: Option<u64>,
    integrator: Option<&str>,
    max_depth: Option<i32>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = integrator
        .map(str::parse::<IntegratorKind>)
        .transpose()
        .map_err(render_error)?;
    let job = RenderJob::new(&scene.scene)
        .overrides(&Overrides {
            integrator: kind,
            max_depth,
            seed,
            ..Overrides::default()
        })
        .map_err(render_error)?;
    let sc = &scene.scene;
    let ex = py
        .detach(|| explain_sample(sc, job.integrator, &job.settings, (x, y), sample))
        .map_err(render_error)?;
    let d = PyDict::new(py);
    d.set_item("integrator", ex.integrator)?;
    d.set_item("pixel", [ex.pixel.0, ex.pixel.1])?;
    d.set_item("sample", ex.sample)?;
    d.set_item("film_point", ex.film_point.to_array())?;
    d.set_item("lens", ex.lens.to_array())?;
    d.set_item("origin", v3(ex.origin))?;
    d.set_item("direction", v3(ex.direction))?;
    d.set_item("radiance", v3(ex.radiance))?;
    let total = ex.root.as_ref().map_or(Color::ZERO, Node::total);
    d.set_item("tree_total", v3(total))?;
    let root = match &ex.root {
        None => None,
        Some(r) => Some(node(py, r, &mut 0)?),
    };
    d.set_item("root", root)?;
    Ok(d)
}

/// Adds `explain` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(explain, m)?)?;
    Ok(())
}
