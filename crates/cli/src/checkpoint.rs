//! Checkpoints of `snell render --checkpoint FILE`: the partial film so far and what it is a film of,
//! so that `snell render --resume FILE` continues the render and ends with the same bits as an
//! uninterrupted one (the film's sums are exact integers; see `snell_render::render::progressive`).
//!
//! File layout (`snell-checkpoint 1`): the line `snell-checkpoint 1\n`, one line of JSON (the
//! [`Meta`]: snell's version, the scene file and a SHA-256 digest of every file it was read from, the
//! `-D` definitions, `--res`, the integrator after overrides, seed, crop, the sample count aimed at and
//! the samples per pixel done, the output file), then the film as `Film::to_bytes`. Written atomically:
//! to `FILE.tmp` in the same folder, flushed to disk (fsync), renamed over `FILE`, and the folder
//! synced, so a crash at any moment leaves either the previous checkpoint or the new one.

use crate::BadInput;
use anyhow::{Context, Result, bail};
use serde_json::{Value, json};
use sha2::{Digest, Sha256};
use snell_render::film::Film;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The first line of a checkpoint file.
pub const MAGIC: &str = "snell-checkpoint 1";

/// What a checkpoint's film is a film of. Two renders with equal metas (but for `spp`, `done` and
/// `output`) take the same samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Meta {
    /// snell's version (`CARGO_PKG_VERSION`).
    pub version: String,
    /// The scene file as given (absolute), or `None` for the built-in showcase.
    pub scene: Option<PathBuf>,
    /// SHA-256 of the scene's files (names relative to the scene file's folder, and contents).
    pub digest: String,
    /// `-D` definitions, in the order given.
    pub defines: Vec<(String, String)>,
    /// `--res`.
    pub res: Option<(u32, u32)>,
    /// The integrator with its parameters after overrides (its `Debug` form).
    pub integrator: String,
    /// The render seed.
    pub seed: u64,
    /// The rendered window.
    pub crop: [u32; 4],
    /// Samples per pixel aimed at.
    pub spp: u32,
    /// Whether `spp` is only the film's limit (a time limit without `--spp`).
    pub unbounded: bool,
    /// Samples per pixel the film holds.
    pub done: u32,
    /// The output image.
    pub output: PathBuf,
    /// The command line's own choices (`None` where the scene's were kept), which `--resume` takes
    /// where its command line is silent.
    pub requested: Requested,
}

/// What the command line of a render asked for, beyond the scene and its definitions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Requested {
    /// `--integrator`.
    pub integrator: Option<String>,
    /// `--max-depth`.
    pub max_depth: Option<i32>,
    /// `--seed`.
    pub seed: Option<u64>,
    /// `--crop`.
    pub crop: Option<[u32; 4]>,
    /// `--spp`.
    pub spp: Option<u32>,
}

impl Requested {
    fn to_json(&self) -> Value {
        json!({
            "integrator": self.integrator,
            "max_depth": self.max_depth,
            "seed": self.seed,
            "crop": self.crop,
            "spp": self.spp,
        })
    }

    fn from_json(v: &Value) -> Option<Requested> {
        let opt = |k: &str| v.get(k).filter(|x| !x.is_null());
        Some(Requested {
            integrator: match opt("integrator") {
                None => None,
                Some(x) => Some(x.as_str()?.to_string()),
            },
            max_depth: match opt("max_depth") {
                None => None,
                Some(x) => Some(i32::try_from(x.as_i64()?).ok()?),
            },
            seed: match opt("seed") {
                None => None,
                Some(x) => Some(x.as_u64()?),
            },
            crop: match opt("crop") {
                None => None,
                Some(x) => Some(
                    x.as_array()?
                        .iter()
                        .map(|c| c.as_u64().and_then(|c| u32::try_from(c).ok()))
                        .collect::<Option<Vec<u32>>>()?
                        .try_into()
                        .ok()?,
                ),
            },
            spp: match opt("spp") {
                None => None,
                Some(x) => Some(u32::try_from(x.as_u64()?).ok()?),
            },
        })
    }
}

/// SHA-256 over the scene's files: per file its name relative to the first file's folder (absolute
/// when outside it) and the SHA-256 of its bytes.
pub fn digest(sources: &[PathBuf]) -> Result<String> {
    let base = sources
        .first()
        .and_then(|p| p.parent())
        .map(Path::to_path_buf);
    let mut h = Sha256::new();
    for p in sources {
        let bytes =
            fs::read(p).with_context(|| format!("reading {} for its digest", p.display()))?;
        let name = base
            .as_ref()
            .and_then(|b| p.strip_prefix(b).ok())
            .unwrap_or(p);
        h.update(name.to_string_lossy().as_bytes());
        h.update([0]);
        h.update(Sha256::digest(&bytes));
    }
    Ok(hex(&h.finalize()))
}

/// The digest standing for the built-in showcase (it has no files; its version is snell's).
pub fn showcase_digest() -> String {
    hex(&Sha256::digest(b"snell built-in showcase"))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl Meta {
    fn to_json(&self) -> Value {
        json!({
            "version": self.version,
            "scene": self.scene.as_ref().map(|p| p.to_string_lossy().into_owned()),
            "digest": self.digest,
            "defines": self.defines.iter().map(|(n, v)| json!([n, v])).collect::<Vec<_>>(),
            "res": self.res.map(|(w, h)| json!([w, h])),
            "integrator": self.integrator,
            "seed": self.seed,
            "crop": self.crop,
            "spp": self.spp,
            "unbounded": self.unbounded,
            "done": self.done,
            "output": self.output.to_string_lossy(),
            "requested": self.requested.to_json(),
        })
    }

    fn from_json(v: &Value) -> Option<Meta> {
        let s = |k: &str| v.get(k)?.as_str().map(str::to_string);
        let u = |k: &str| v.get(k)?.as_u64();
        let pair = |x: &Value| -> Option<(u64, u64)> {
            let a = x.as_array()?;
            Some((a.first()?.as_u64()?, a.get(1)?.as_u64()?))
        };
        let crop: Vec<u32> = v
            .get("crop")?
            .as_array()?
            .iter()
            .map(|x| x.as_u64().and_then(|x| u32::try_from(x).ok()))
            .collect::<Option<_>>()?;
        Some(Meta {
            version: s("version")?,
            scene: match v.get("scene")? {
                Value::Null => None,
                x => Some(PathBuf::from(x.as_str()?)),
            },
            digest: s("digest")?,
            defines: v
                .get("defines")?
                .as_array()?
                .iter()
                .map(|d| {
                    let a = d.as_array()?;
                    Some((
                        a.first()?.as_str()?.to_string(),
                        a.get(1)?.as_str()?.to_string(),
                    ))
                })
                .collect::<Option<_>>()?,
            res: match v.get("res")? {
                Value::Null => None,
                x => {
                    let (w, h) = pair(x)?;
                    Some((u32::try_from(w).ok()?, u32::try_from(h).ok()?))
                }
            },
            integrator: s("integrator")?,
            seed: u("seed")?,
            crop: crop.try_into().ok()?,
            spp: u32::try_from(u("spp")?).ok()?,
            unbounded: v.get("unbounded")?.as_bool()?,
            done: u32::try_from(u("done")?).ok()?,
            output: PathBuf::from(s("output")?),
            requested: Requested::from_json(v.get("requested")?)?,
        })
    }

    /// Refuses to continue `self` (the checkpoint's) as `now` (this render) unless both take the
    /// same samples: the same version, scene files, definitions, film size, integrator, seed, crop.
    pub fn check_resumable(&self, now: &Meta, file: &Path) -> Result<()> {
        let differ = |what: &str, then: String, here: String| -> Result<()> {
            bail!(BadInput(format!(
                "--resume: {} was written for {what} {then}, but this render has {what} {here}; \
                 resume with the same scene and settings, or start a new render",
                file.display()
            )))
        };
        if self.version != now.version {
            return differ("snell version", self.version.clone(), now.version.clone());
        }
        if self.digest != now.digest {
            let name = |s: &Option<PathBuf>| {
                s.as_ref()
                    .map_or("the built-in showcase".into(), |p| p.display().to_string())
            };
            bail!(BadInput(format!(
                "--resume: {} was written for another scene: the files of {} differ from those \
                 the checkpoint was made from (of {}); start a new render",
                file.display(),
                name(&now.scene),
                name(&self.scene)
            )));
        }
        let defs = |d: &[(String, String)]| {
            let v: Vec<String> = d.iter().map(|(n, v)| format!("-D {n}={v}")).collect();
            if v.is_empty() {
                "none".into()
            } else {
                v.join(" ")
            }
        };
        if self.defines != now.defines {
            return differ("definitions", defs(&self.defines), defs(&now.defines));
        }
        if self.res != now.res {
            let r =
                |r: Option<(u32, u32)>| r.map_or("the scene's".into(), |(w, h)| format!("{w},{h}"));
            return differ("--res", r(self.res), r(now.res));
        }
        if self.integrator != now.integrator {
            return differ(
                "integrator",
                self.integrator.clone(),
                now.integrator.clone(),
            );
        }
        if self.seed != now.seed {
            return differ("seed", self.seed.to_string(), now.seed.to_string());
        }
        if self.crop != now.crop {
            return differ(
                "crop",
                format!("{:?}", self.crop),
                format!("{:?}", now.crop),
            );
        }
        if now.spp < self.done {
            bail!(BadInput(format!(
                "--resume: {} already holds {} samples per pixel, more than the {} asked for",
                file.display(),
                self.done,
                now.spp
            )));
        }
        Ok(())
    }
}

/// Writes a checkpoint atomically (see the module documentation). `fault` (a test hook) stops the
/// process half-way through writing the temporary file.
pub fn write(path: &Path, meta: &Meta, film: &Film, fault: bool) -> Result<()> {
    let mut bytes = Vec::new();
    bytes.extend_from_slice(MAGIC.as_bytes());
    bytes.push(b'\n');
    bytes.extend_from_slice(meta.to_json().to_string().as_bytes());
    bytes.push(b'\n');
    bytes.extend_from_slice(&film.to_bytes());
    let tmp = tmp_path(path);
    let ctx = || format!("writing the checkpoint {}", path.display());
    {
        let mut f = fs::File::create(&tmp).with_context(ctx)?;
        if fault {
            let _ = f.write_all(&bytes[..bytes.len() / 2]);
            let _ = f.sync_all();
            std::process::abort();
        }
        f.write_all(&bytes).with_context(ctx)?;
        f.sync_all().with_context(ctx)?;
    }
    fs::rename(&tmp, path).with_context(ctx)?;
    // The rename is durable once the folder is synced (not possible everywhere: best effort).
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
        && let Ok(d) = fs::File::open(dir)
    {
        let _ = d.sync_all();
    }
    Ok(())
}

fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Reads a checkpoint written by [`write`].
pub fn read(path: &Path) -> Result<(Meta, Film)> {
    let bytes = fs::read(path)
        .with_context(|| format!("--resume: reading the checkpoint {}", path.display()))
        .map_err(|e| BadInput(format!("{e:#}")))?;
    let bad = |why: &str| {
        BadInput(format!(
            "--resume: {} is not a snell checkpoint ({why}); expected a file written by \
             `snell render --checkpoint`",
            path.display()
        ))
    };
    let mut lines = bytes.splitn(3, |&b| b == b'\n');
    let (Some(magic), Some(json), Some(film)) = (lines.next(), lines.next(), lines.next()) else {
        bail!(bad("too short"));
    };
    if magic != MAGIC.as_bytes() {
        if magic.starts_with(b"snell-checkpoint ") {
            bail!(bad(&format!(
                "format '{}', this snell reads '{MAGIC}'",
                String::from_utf8_lossy(magic)
            )));
        }
        bail!(bad("no 'snell-checkpoint' line"));
    }
    let meta = serde_json::from_slice::<Value>(json)
        .ok()
        .as_ref()
        .and_then(Meta::from_json)
        .ok_or_else(|| bad("its settings line is damaged"))?;
    let film = Film::from_bytes(film).map_err(|e| bad(&format!("its film is damaged: {e}")))?;
    Ok((meta, film))
}
