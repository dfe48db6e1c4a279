//! Reading a run's particle frames back: `particles.pvd` and the VTU files it lists.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, ensure, Context, Result};
use vtkio::model::{Attribute, DataSet, Vtk};

use super::{phase_colour, MOVING, WALL};

/// The particle arrays of one frame that the pictures need.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Particles {
    /// Horizontal positions (m).
    pub(super) x: Vec<f64>,
    /// Vertical positions (m), z up.
    pub(super) z: Vec<f64>,
    /// Phase index (0 water, 1 oil, …).
    pub(super) phase: Vec<u8>,
    /// 0 fluid, otherwise boundary.
    pub(super) kind: Vec<u8>,
    /// Rigid body of a boundary particle: 0 fixed walls, 1.. moving bodies.
    pub(super) body: Vec<u16>,
}

impl Particles {
    pub(super) fn len(&self) -> usize {
        self.x.len()
    }

    /// The drawing colour of particle `i`.
    pub(super) fn colour(&self, i: usize) -> [u8; 3] {
        if self.kind[i] != 0 {
            if self.body[i] == 0 {
                WALL
            } else {
                MOVING
            }
        } else {
            phase_colour(self.phase[i])
        }
    }

    /// Drawing layer of particle `i`: water, then oil and the other phases, then walls, then
    /// moving bodies, so that a thin oil slick over water and a boom in the fluid stay visible.
    pub(super) fn layer(&self, i: usize) -> usize {
        if self.kind[i] != 0 {
            if self.body[i] == 0 {
                2
            } else {
                3
            }
        } else if self.phase[i] == 0 {
            0
        } else {
            1
        }
    }
}

/// Reads the frame list of a `.pvd` collection: `(time, absolute VTU path)` in file order.
pub(super) fn read_pvd(path: &Path) -> Result<Vec<(f64, PathBuf)>> {
    let text = fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut entries = Vec::new();
    for (n, tag) in text.split("<DataSet").skip(1).enumerate() {
        let tag = tag.split('>').next().unwrap_or("");
        let attr = |name: &str| -> Result<String> {
            xml_attribute(tag, name).ok_or_else(|| {
                anyhow!(
                    "{}: DataSet entry {} has no `{name}` attribute",
                    path.display(),
                    n + 1
                )
            })
        };
        let t_text = attr("timestep")?;
        let t: f64 = t_text.trim().parse().with_context(|| {
            format!(
                "{}: DataSet entry {} has a bad timestep {t_text:?}",
                path.display(),
                n + 1
            )
        })?;
        entries.push((t, dir.join(attr("file")?)));
    }
    Ok(entries)
}

/// The unescaped value of attribute `name` in the inside of an XML start tag.
pub(super) fn xml_attribute(tag: &str, name: &str) -> Option<String> {
    let mut rest = tag;
    loop {
        let at = rest.find(name)?;
        let before_ok = at == 0 || rest[..at].ends_with(char::is_whitespace);
        let after = rest[at + name.len()..].trim_start();
        if before_ok {
            if let Some(after) = after.strip_prefix('=') {
                let after = after.trim_start();
                let quote = after.chars().next()?;
                if quote == '"' || quote == '\'' {
                    let value = &after[1..];
                    let end = value.find(quote)?;
                    return Some(xml_unescape(&value[..end]));
                }
            }
        }
        rest = &rest[at + name.len()..];
    }
}

/// Undoes the five predefined XML entities.
pub(super) fn xml_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// Reads the positions, phases, kinds and bodies of one VTU frame.
pub(super) fn read_particles(path: &Path) -> Result<Particles> {
    let context = || format!("reading particle frame {}", path.display());
    let vtk = Vtk::import(path)
        .map_err(|e| anyhow!("{e}"))
        .with_context(context)?;
    let piece = match vtk.data {
        DataSet::UnstructuredGrid { mut pieces, .. } if pieces.len() == 1 => pieces
            .remove(0)
            .into_loaded_piece_data(Some(path))
            .map_err(|e| anyhow!("{e}"))
            .with_context(context)?,
        DataSet::UnstructuredGrid { pieces, .. } => bail!(
            "{}: expected one UnstructuredGrid piece, found {}",
            path.display(),
            pieces.len()
        ),
        _ => bail!("{}: not a VTK UnstructuredGrid file", path.display()),
    };
    let points: Vec<f64> = piece
        .points
        .cast_into()
        .ok_or_else(|| anyhow!("{}: point coordinates are not numeric", path.display()))?;
    ensure!(
        points.len().is_multiple_of(3),
        "{}: {} point coordinates is not a multiple of 3",
        path.display(),
        points.len()
    );
    let n = points.len() / 3;
    let array = |name: &str| -> Result<Option<Vec<f64>>> {
        let Some(data) = piece.data.point.iter().find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => Some(d),
            _ => None,
        }) else {
            return Ok(None);
        };
        let values: Vec<f64> = data
            .data
            .cast_into()
            .ok_or_else(|| anyhow!("{}: point array `{name}` is not numeric", path.display()))?;
        ensure!(
            values.len() == n,
            "{}: point array `{name}` has {} values for {n} points",
            path.display(),
            values.len()
        );
        Ok(Some(values))
    };
    let required = |name: &str| -> Result<Vec<f64>> {
        array(name)?.ok_or_else(|| {
            anyhow!(
                "{}: the point array `{name}` is missing (needed to colour the particles)",
                path.display()
            )
        })
    };
    let to_u8 = |v: Vec<f64>| v.into_iter().map(|x| x as u8).collect::<Vec<u8>>();
    let phase = to_u8(required("phase")?);
    let kind = to_u8(required("kind")?);
    let body = match array("body")? {
        Some(v) => v.into_iter().map(|x| x as u16).collect(),
        None => vec![0; n],
    };
    let (x, z) = points.chunks_exact(3).map(|p| (p[0], p[1])).unzip();
    Ok(Particles {
        x,
        z,
        phase,
        kind,
        body,
    })
}
