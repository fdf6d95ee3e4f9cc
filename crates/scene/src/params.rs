//! A plugin's parameters: the typed values (`<float name=…>`, `<rgb …>`, `<transform …>`) and nested or
//! referenced objects inside its element, read by name with defaults. Every name a plugin asks for is
//! remembered, so a parameter nobody asked for is reported with the nearest accepted names.

use crate::error::{Location, SceneError, Warning, suggest};
use crate::xml::Elem;
use glam::{Affine3A, DMat4, DVec3, DVec4, Vec3};
use snell_render::Color;
use std::cell::{Cell, RefCell};
use std::collections::HashMap;

/// Element names that hold a value.
pub(crate) const VALUE_TAGS: &[&str] = &[
    "float",
    "integer",
    "boolean",
    "string",
    "rgb",
    "spectrum",
    "point",
    "vector",
    "transform",
];
/// Element names that hold an object.
pub(crate) const OBJECT_TAGS: &[&str] = &[
    "bsdf",
    "texture",
    "emitter",
    "shape",
    "sensor",
    "film",
    "sampler",
    "rfilter",
    "integrator",
    "medium",
    "phase",
    "volume",
    "ref",
];

pub(crate) fn bad(
    loc: &Location,
    what: &str,
    found: impl Into<String>,
    expected: &str,
) -> SceneError {
    SceneError::BadValue {
        location: loc.clone(),
        what: what.to_string(),
        found: found.into(),
        expected: expected.to_string(),
    }
}

/// Parses a finite number.
pub(crate) fn parse_f64(s: &str, loc: &Location, what: &str) -> Result<f64, SceneError> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(bad(
            loc,
            what,
            format!("'{s}'"),
            "a finite number such as 1.5",
        )),
    }
}

/// Parses a list of numbers separated by commas and/or white space.
pub(crate) fn parse_list(s: &str, loc: &Location, what: &str) -> Result<Vec<f64>, SceneError> {
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    bad(
                        loc,
                        what,
                        format!("'{t}' in '{s}'"),
                        "finite numbers separated by commas or spaces",
                    )
                })
        })
        .collect()
}

/// One value parameter.
struct ValueEntry<'a> {
    name: String,
    elem: &'a Elem,
    used: Cell<bool>,
}

/// One nested or referenced object.
pub(crate) struct ObjectEntry<'a> {
    /// The `name` attribute, if any (e.g. `reflectance` for a texture).
    pub name: Option<String>,
    /// The object's element (for a `<ref>`, the element it refers to).
    pub elem: &'a Elem,
    /// Where the object appears (the `<ref>` itself for a reference).
    pub loc: Location,
    used: Cell<bool>,
}

/// The parameters of one plugin instance.
pub(crate) struct Params<'a> {
    /// "bsdf 'diffuse'", for messages.
    pub plugin: String,
    /// The plugin's element.
    pub elem: &'a Elem,
    values: Vec<ValueEntry<'a>>,
    objects: Vec<ObjectEntry<'a>>,
    accepted: RefCell<Vec<&'static str>>,
}

impl<'a> Params<'a> {
    /// Collects the children of `elem`; `<ref id>` are resolved through `ids`.
    pub fn new(elem: &'a Elem, ids: &HashMap<String, &'a Elem>) -> Result<Self, SceneError> {
        let ty = elem.attr("type").map(|a| a.value.as_str()).unwrap_or("");
        let mut p = Params {
            plugin: format!("{} '{ty}'", elem.tag),
            elem,
            values: Vec::new(),
            objects: Vec::new(),
            accepted: RefCell::new(Vec::new()),
        };
        for c in &elem.children {
            if VALUE_TAGS.contains(&c.tag.as_str()) {
                let name = c.required("name")?.value.clone();
                if let Some(prev) = p.values.iter().find(|v| v.name == name) {
                    return Err(SceneError::Structure {
                        location: c.loc.clone(),
                        message: format!(
                            "parameter '{name}' of {} is given twice (first at {})",
                            p.plugin, prev.elem.loc
                        ),
                    });
                }
                p.values.push(ValueEntry {
                    name,
                    elem: c,
                    used: Cell::new(false),
                });
            } else if c.tag == "ref" {
                c.check_attrs(&["id", "name"])?;
                let id = c.required("id")?;
                let target = ids.get(&id.value).copied().ok_or_else(|| {
                    let known: Vec<&str> = ids.keys().map(String::as_str).collect();
                    SceneError::Unknown {
                        location: id.loc.clone(),
                        what: "object id in <ref>".into(),
                        found: id.value.clone(),
                        suggestions: suggest(&id.value, known.iter().copied()),
                        accepted: {
                            let mut k: Vec<String> = known.iter().map(|s| s.to_string()).collect();
                            k.sort();
                            k
                        },
                    }
                })?;
                p.objects.push(ObjectEntry {
                    name: c.attr("name").map(|a| a.value.clone()),
                    elem: target,
                    loc: c.loc.clone(),
                    used: Cell::new(false),
                });
            } else if OBJECT_TAGS.contains(&c.tag.as_str()) {
                p.objects.push(ObjectEntry {
                    name: c.attr("name").map(|a| a.value.clone()),
                    elem: c,
                    loc: c.loc.clone(),
                    used: Cell::new(false),
                });
            } else {
                let all: Vec<&str> = VALUE_TAGS.iter().chain(OBJECT_TAGS).copied().collect();
                return Err(SceneError::Unknown {
                    location: c.loc.clone(),
                    what: format!("element inside <{}>", elem.tag),
                    found: format!("<{}>", c.tag),
                    suggestions: suggest(&c.tag, all.iter().copied())
                        .into_iter()
                        .map(|s| format!("<{s}>"))
                        .collect(),
                    accepted: all.iter().map(|s| format!("<{s}>")).collect(),
                });
            }
        }
        Ok(p)
    }

    /// The location of the plugin's element.
    pub fn loc(&self) -> &Location {
        &self.elem.loc
    }

    fn take(&self, name: &'static str) -> Option<&'a Elem> {
        self.accepted.borrow_mut().push(name);
        self.values.iter().find(|v| v.name == name).map(|v| {
            v.used.set(true);
            v.elem
        })
    }

    /// Whether the parameter is given (does not mark it used).
    pub fn has(&self, name: &str) -> bool {
        self.values.iter().any(|v| v.name == name)
    }

    fn wrong_type(&self, e: &Elem, name: &str, expected: &str) -> SceneError {
        bad(
            &e.loc,
            &format!("parameter '{name}' of {}", self.plugin),
            format!("a <{}>", e.tag),
            expected,
        )
    }

    fn value_attr<'e>(&self, e: &'e Elem, name: &str) -> Result<&'e crate::xml::Attr, SceneError> {
        e.check_attrs(&["name", "value"])?;
        e.attr("value").ok_or_else(|| SceneError::Structure {
            location: e.loc.clone(),
            message: format!(
                "<{}> for parameter '{name}' of {} needs a 'value' attribute",
                e.tag, self.plugin
            ),
        })
    }

    fn what(&self, name: &str) -> String {
        format!("parameter '{name}' of {}", self.plugin)
    }

    /// A `<float>` (an `<integer>` is accepted too), or `None`.
    pub fn float_opt(&self, name: &'static str) -> Result<Option<f32>, SceneError> {
        let Some(e) = self.take(name) else {
            return Ok(None);
        };
        if e.tag != "float" && e.tag != "integer" {
            return Err(self.wrong_type(e, name, "a <float>"));
        }
        let a = self.value_attr(e, name)?;
        let v = parse_f64(&a.value, &a.loc, &self.what(name))?;
        let f = v as f32;
        if !f.is_finite() {
            return Err(bad(
                &a.loc,
                &self.what(name),
                &a.value,
                "a number within f32 range",
            ));
        }
        Ok(Some(f))
    }

    /// A `<float>` with a default.
    pub fn float(&self, name: &'static str, default: f32) -> Result<f32, SceneError> {
        Ok(self.float_opt(name)?.unwrap_or(default))
    }

    /// A `<float>` that must satisfy `ok`, described by `expected`.
    pub fn float_checked(
        &self,
        name: &'static str,
        default: f32,
        ok: impl Fn(f32) -> bool,
        expected: &str,
    ) -> Result<f32, SceneError> {
        let v = self.float(name, default)?;
        if !ok(v) {
            let loc = self.loc_of(name);
            return Err(bad(&loc, &self.what(name), v.to_string(), expected));
        }
        Ok(v)
    }

    /// Where parameter `name` is given (or the plugin's element).
    pub fn loc_of(&self, name: &str) -> Location {
        self.values
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.elem.loc.clone())
            .unwrap_or_else(|| self.elem.loc.clone())
    }

    /// An `<integer>`, or `None`.
    pub fn int_opt(&self, name: &'static str) -> Result<Option<i64>, SceneError> {
        let Some(e) = self.take(name) else {
            return Ok(None);
        };
        if e.tag != "integer" {
            return Err(self.wrong_type(e, name, "an <integer>"));
        }
        let a = self.value_attr(e, name)?;
        a.value.trim().parse::<i64>().map(Some).map_err(|_| {
            bad(
                &a.loc,
                &self.what(name),
                format!("'{}'", a.value),
                "a whole number such as 16",
            )
        })
    }

    /// An `<integer>` with a default, within `range`.
    pub fn int(
        &self,
        name: &'static str,
        default: i64,
        range: std::ops::RangeInclusive<i64>,
    ) -> Result<i64, SceneError> {
        let v = self.int_opt(name)?.unwrap_or(default);
        if !range.contains(&v) {
            return Err(bad(
                &self.loc_of(name),
                &self.what(name),
                v.to_string(),
                &format!("a whole number in {}..={}", range.start(), range.end()),
            ));
        }
        Ok(v)
    }

    /// A `<boolean>` with a default.
    pub fn bool(&self, name: &'static str, default: bool) -> Result<bool, SceneError> {
        let Some(e) = self.take(name) else {
            return Ok(default);
        };
        if e.tag != "boolean" {
            return Err(self.wrong_type(e, name, "a <boolean>"));
        }
        let a = self.value_attr(e, name)?;
        match a.value.trim().to_ascii_lowercase().as_str() {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(bad(
                &a.loc,
                &self.what(name),
                format!("'{}'", a.value),
                "true or false",
            )),
        }
    }

    /// A `<string>`, or `None`, with the location of its value.
    pub fn string_opt(&self, name: &'static str) -> Result<Option<(String, Location)>, SceneError> {
        let Some(e) = self.take(name) else {
            return Ok(None);
        };
        if e.tag != "string" {
            return Err(self.wrong_type(e, name, "a <string>"));
        }
        let a = self.value_attr(e, name)?;
        Ok(Some((a.value.clone(), a.loc.clone())))
    }

    /// A `<string>` with a default.
    pub fn string(
        &self,
        name: &'static str,
        default: &str,
    ) -> Result<(String, Location), SceneError> {
        Ok(self
            .string_opt(name)?
            .unwrap_or_else(|| (default.to_string(), self.elem.loc.clone())))
    }

    /// An `<rgb>`, a constant `<spectrum>` or a `<float>` (grey), or `None`.
    pub fn color_opt(&self, name: &'static str) -> Result<Option<Color>, SceneError> {
        let Some(e) = self.take(name) else {
            return Ok(None);
        };
        color_of(e, &self.what(name)).map(Some)
    }

    /// A colour parameter that must be ≥ 0; a nested texture here is reported as not supported.
    pub fn color(&self, name: &'static str, default: Color) -> Result<Color, SceneError> {
        if let Some(o) = self
            .objects
            .iter()
            .find(|o| o.name.as_deref() == Some(name))
        {
            return Err(SceneError::Unsupported {
                location: o.loc.clone(),
                what: format!(
                    "a <{}> for parameter '{name}' of {}",
                    o.elem.tag, self.plugin
                ),
                hint: Some("give a constant <rgb>, <spectrum> or <float>".into()),
            });
        }
        Ok(self.color_opt(name)?.unwrap_or(default))
    }

    /// A `<point>` (or `<vector>`), or `None`.
    pub fn point_opt(&self, name: &'static str) -> Result<Option<Vec3>, SceneError> {
        let Some(e) = self.take(name) else {
            return Ok(None);
        };
        if e.tag != "point" && e.tag != "vector" {
            return Err(self.wrong_type(e, name, "a <point> or <vector>"));
        }
        vec3_of(e, &self.what(name), 0.0).map(Some)
    }

    /// A `<transform>` (identity if absent).
    pub fn transform(&self, name: &'static str) -> Result<Affine3A, SceneError> {
        let Some(e) = self.take(name) else {
            return Ok(Affine3A::IDENTITY);
        };
        if e.tag != "transform" {
            return Err(self.wrong_type(e, name, "a <transform>"));
        }
        crate::transform::parse(e)
    }

    /// The raw element of a value parameter (marks it used), for parameters of several types.
    pub fn raw(&self, name: &'static str) -> Option<&'a Elem> {
        self.take(name)
    }

    /// The nested objects of element kind `tag` (e.g. "bsdf"), marking them used.
    pub fn objects(&self, tag: &str) -> Vec<&ObjectEntry<'a>> {
        self.objects
            .iter()
            .filter(|o| o.elem.tag == tag)
            .inspect(|o| o.used.set(true))
            .collect()
    }

    /// The nested object named `name` (any kind), marking it used.
    pub fn named_object(&self, name: &'static str) -> Option<&ObjectEntry<'a>> {
        self.accepted.borrow_mut().push(name);
        self.objects
            .iter()
            .find(|o| o.name.as_deref() == Some(name))
            .inspect(|o| o.used.set(true))
    }

    /// Ends reading: parameters in `harmless` become warnings (name, why it is harmless); any other
    /// parameter or object nobody asked for is an error naming the nearest accepted names.
    pub fn finish(
        &self,
        harmless: &[(&str, &str)],
        warnings: &mut Vec<Warning>,
    ) -> Result<(), SceneError> {
        let accepted: Vec<&str> = {
            let mut a: Vec<&str> = self.accepted.borrow().clone();
            a.extend(harmless.iter().map(|h| h.0));
            a.sort();
            a.dedup();
            a
        };
        for v in &self.values {
            if v.used.get() {
                continue;
            }
            if let Some((_, why)) = harmless.iter().find(|h| h.0 == v.name) {
                warnings.push(Warning {
                    location: v.elem.loc.clone(),
                    message: format!(
                        "parameter '{}' of {} is ignored: {why}",
                        v.name, self.plugin
                    ),
                });
                continue;
            }
            return Err(SceneError::Unknown {
                location: v.elem.loc.clone(),
                what: format!("parameter of {}", self.plugin),
                found: v.name.clone(),
                suggestions: suggest(&v.name, accepted.iter().copied()),
                accepted: accepted.iter().map(|s| s.to_string()).collect(),
            });
        }
        for o in &self.objects {
            if !o.used.get() {
                return Err(SceneError::Structure {
                    location: o.loc.clone(),
                    message: format!(
                        "a <{}>{} cannot go inside {}",
                        o.elem.tag,
                        o.name
                            .as_ref()
                            .map(|n| format!(" named '{n}'"))
                            .unwrap_or_default(),
                        self.plugin
                    ),
                });
            }
        }
        Ok(())
    }
}

/// A colour from `<rgb>`, a constant `<spectrum>` or a `<float>`; must be finite and ≥ 0.
pub(crate) fn color_of(e: &Elem, what: &str) -> Result<Color, SceneError> {
    let c = match e.tag.as_str() {
        "rgb" => {
            e.check_attrs(&["name", "value"])?;
            let a = e.required("value")?;
            let v = parse_list(&a.value, &a.loc, what)?;
            match v[..] {
                [g] => Color::splat(g as f32),
                [r, g, b] => Color::new(r as f32, g as f32, b as f32),
                _ => {
                    return Err(bad(
                        &a.loc,
                        what,
                        format!("'{}' ({} numbers)", a.value, v.len()),
                        "three numbers 'r, g, b' (or one for grey)",
                    ));
                }
            }
        }
        "spectrum" => {
            e.check_attrs(&["name", "value", "filename"])?;
            if e.attr("filename").is_some() {
                return Err(SceneError::Unsupported {
                    location: e.loc.clone(),
                    what: format!("a <spectrum> read from a file ({what})"),
                    hint: Some("give a constant value or an <rgb>".into()),
                });
            }
            let a = e.required("value")?;
            if a.value.contains(':') {
                return Err(SceneError::Unsupported {
                    location: a.loc.clone(),
                    what: format!("a sampled <spectrum> 'λ:value, …' ({what})"),
                    hint: Some("snell renders in RGB: give a constant value or an <rgb>".into()),
                });
            }
            Color::splat(parse_f64(&a.value, &a.loc, what)? as f32)
        }
        "float" | "integer" => {
            e.check_attrs(&["name", "value"])?;
            let a = e.required("value")?;
            Color::splat(parse_f64(&a.value, &a.loc, what)? as f32)
        }
        _ => {
            return Err(bad(
                &e.loc,
                what,
                format!("a <{}>", e.tag),
                "an <rgb>, <spectrum> or <float>",
            ));
        }
    };
    if !(c.is_finite() && c.min_element() >= 0.0) {
        return Err(bad(&e.loc, what, format!("{c}"), "finite values ≥ 0"));
    }
    Ok(c)
}

/// A 3-vector from `value="x, y, z"` or the attributes `x`, `y`, `z` (each defaulting to `missing`).
pub(crate) fn vec3_of(e: &Elem, what: &str, missing: f64) -> Result<Vec3, SceneError> {
    Ok(dvec3_of(e, what, missing)?.as_vec3())
}

pub(crate) fn dvec3_of(e: &Elem, what: &str, missing: f64) -> Result<DVec3, SceneError> {
    e.check_attrs(&["name", "value", "x", "y", "z"])?;
    if let Some(a) = e.attr("value") {
        if ["x", "y", "z"].iter().any(|k| e.attr(k).is_some()) {
            return Err(SceneError::Structure {
                location: a.loc.clone(),
                message: format!(
                    "<{}> has both 'value' and x/y/z; give one or the other",
                    e.tag
                ),
            });
        }
        let v = parse_list(&a.value, &a.loc, what)?;
        return match v[..] {
            [x, y, z] => Ok(DVec3::new(x, y, z)),
            _ => Err(bad(
                &a.loc,
                what,
                format!("'{}' ({} numbers)", a.value, v.len()),
                "three numbers 'x, y, z'",
            )),
        };
    }
    let mut out = [missing; 3];
    for (i, k) in ["x", "y", "z"].iter().enumerate() {
        if let Some(a) = e.attr(k) {
            out[i] = parse_f64(&a.value, &a.loc, what)?;
        }
    }
    Ok(DVec3::from_array(out))
}

/// A 4×4 matrix from 16 (or 9, for the linear part) numbers in row-major order.
pub(crate) fn matrix_of(e: &Elem, what: &str) -> Result<DMat4, SceneError> {
    e.check_attrs(&["value"])?;
    let a = e.required("value")?;
    let v = parse_list(&a.value, &a.loc, what)?;
    let rows: [DVec4; 4] = match v.len() {
        16 => [0, 1, 2, 3].map(|r| DVec4::new(v[4 * r], v[4 * r + 1], v[4 * r + 2], v[4 * r + 3])),
        9 => [
            DVec4::new(v[0], v[1], v[2], 0.0),
            DVec4::new(v[3], v[4], v[5], 0.0),
            DVec4::new(v[6], v[7], v[8], 0.0),
            DVec4::W,
        ],
        n => {
            return Err(bad(
                &a.loc,
                what,
                format!("{n} numbers"),
                "16 numbers (a 4×4 matrix, row by row) or 9 (3×3)",
            ));
        }
    };
    Ok(DMat4::from_cols(rows[0], rows[1], rows[2], rows[3]).transpose())
}
