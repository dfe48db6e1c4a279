//! ParaView output: one VTK XML UnstructuredGrid (`.vtu`) file per frame, and a `.pvd`
//! collection that lists the frames with their times.
//!
//! The solver is 2-D in the (x, z) plane with z pointing up. ParaView's default view looks
//! down the z axis, so particles are written at VTK coordinates `(x, z, 0)`: the vertical axis
//! becomes VTK's y axis and the third coordinate is 0. Velocities are mapped the same way,
//! `(vx, vz, 0)`.
//!
//! Data arrays are written by `vtkio` in its `binary` format (base64 of raw little-endian values
//! with a 64-bit size header, uncompressed), so values are stored exactly.

use std::fmt::Write as _;
use std::io;
use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};

use super::atomic::write_atomic_string;
use sph_physics::particles::Array;

/// A VTK point-data attribute of one extra array.
fn attribute(name: &str, a: &Array) -> Attribute {
    match a {
        Array::F64(v) => Attribute::scalars(name, 1).with_data(v.to_vec()),
        Array::U8(v) => Attribute::generic(name, 1).with_data(v.to_vec()),
        Array::U16(v) => Attribute::generic(name, 1).with_data(v.to_vec()),
        Array::U32(v) => Attribute::generic(name, 1).with_data(v.to_vec()),
        Array::Kind(v) => {
            Attribute::generic(name, 1).with_data(v.iter().map(|&k| k as u8).collect::<Vec<u8>>())
        }
    }
}

/// Borrowed per-particle arrays of one output frame; all slices must have the same length.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Horizontal positions (m).
    pub x: &'a [f64],
    /// Vertical positions (m), z up.
    pub z: &'a [f64],
    /// Horizontal velocities (m/s).
    pub vx: &'a [f64],
    /// Vertical velocities (m/s).
    pub vz: &'a [f64],
    /// Densities (kg/m³).
    pub rho: &'a [f64],
    /// Pressures (Pa).
    pub p: &'a [f64],
    /// Phase index of each particle (e.g. 0 water, 1 oil).
    pub phase: &'a [u8],
    /// Particle kind: 0 fluid, 1 boundary (wall).
    pub kind: &'a [u8],
    /// Persistent particle ids.
    pub id: &'a [u32],
    /// Rigid body of each boundary particle: 0 fixed walls, 1.. the paddles then the booms in
    /// case order; 0 for fluid.
    pub body: &'a [u16],
    /// Further per-particle arrays, written under their own names (a run passes every
    /// position-indexed array of [`sph_physics::Particles::ARRAYS`] not named above, so a new
    /// array reaches the VTU files with no change here).
    pub extra: &'a [(&'static str, Array<'a>)],
}

impl Frame<'_> {
    /// Number of particles, after checking that all arrays agree on it.
    fn checked_len(&self) -> io::Result<usize> {
        let n = self.x.len();
        let lens = [
            ("z", self.z.len()),
            ("vx", self.vx.len()),
            ("vz", self.vz.len()),
            ("rho", self.rho.len()),
            ("p", self.p.len()),
            ("phase", self.phase.len()),
            ("kind", self.kind.len()),
            ("id", self.id.len()),
            ("body", self.body.len()),
        ];
        let extra = self.extra.iter().map(|(name, a)| (*name, a.len()));
        let lens = lens.into_iter().chain(extra);
        for (name, len) in lens {
            if len != n {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!("frame array `{name}` has {len} entries but `x` has {n}"),
                ));
            }
        }
        Ok(n)
    }
}

/// Writes `frame` as a VTK XML UnstructuredGrid file at `path` (atomically).
///
/// Every particle is a point at `(x, z, 0)` and a `VTK_VERTEX` cell. Point data arrays:
/// `velocity` (3 components `vx, vz, 0`, Float64), `density` and `pressure` (Float64),
/// `phase` and `kind` (UInt8; kind 0 fluid, 1 wall), `id` (UInt32) and `body` (UInt16: 0 fixed
/// walls and fluid, 1.. the paddles then the booms). A finite `time` is
/// stored as the data set's field data `TimeValue` (Float64), which ParaView shows as the
/// frame time when the file is opened on its own.
///
/// # Errors
///
/// [`io::ErrorKind::InvalidInput`] if the frame's arrays differ in length, otherwise any error
/// from encoding or writing.
pub fn write_vtu(path: &Path, frame: &Frame, time: f64) -> io::Result<()> {
    let xml = vtu_string(frame, time)?;
    write_atomic_string(path, &xml)
}

/// Builds the complete `.vtu` document for `frame`.
fn vtu_string(frame: &Frame, time: f64) -> io::Result<String> {
    let n = frame.checked_len()?;

    let mut points = Vec::with_capacity(3 * n);
    let mut velocity = Vec::with_capacity(3 * n);
    for i in 0..n {
        points.extend_from_slice(&[frame.x[i], frame.z[i], 0.0]);
        velocity.extend_from_slice(&[frame.vx[i], frame.vz[i], 0.0]);
    }

    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: points.into(),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    connectivity: (0..n as u64).collect(),
                    offsets: (1..=n as u64).collect(),
                },
                types: vec![CellType::Vertex; n],
            },
            data: Attributes {
                point: vec![
                    Attribute::vectors("velocity").with_data(velocity),
                    Attribute::scalars("density", 1).with_data(frame.rho.to_vec()),
                    Attribute::scalars("pressure", 1).with_data(frame.p.to_vec()),
                    Attribute::generic("phase", 1).with_data(frame.phase.to_vec()),
                    Attribute::generic("kind", 1).with_data(frame.kind.to_vec()),
                    Attribute::generic("id", 1).with_data(frame.id.to_vec()),
                    Attribute::generic("body", 1).with_data(frame.body.to_vec()),
                ]
                .into_iter()
                .chain(frame.extra.iter().map(|(name, a)| attribute(name, a)))
                .collect(),
                cell: Vec::new(),
            },
        }),
    };

    let mut bytes = Vec::new();
    vtk.write_xml(&mut bytes)
        .map_err(|e| io::Error::other(format!("VTK XML encoding failed: {e}")))?;
    let body = String::from_utf8(bytes)
        .map_err(|e| io::Error::other(format!("VTK XML is not UTF-8: {e}")))?;

    // vtkio's XML model has no data-set level <FieldData>, and it omits zero-valued counts
    // (which VTK's reader requires), so patch both into the generated text.
    let mut extra = String::new();
    if time.is_finite() {
        write!(
            extra,
            "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" \
             format=\"ascii\">{time}</DataArray></FieldData>"
        )
        .expect("writing to a String cannot fail");
    }
    let body = if n == 0 {
        body.replacen(
            "<Piece>",
            "<Piece NumberOfPoints=\"0\" NumberOfCells=\"0\">",
            1,
        )
    } else {
        body
    };
    let marker = "<UnstructuredGrid>";
    let body = match body.find(marker) {
        Some(at) if !extra.is_empty() => {
            let at = at + marker.len();
            format!("{}{}{}", &body[..at], extra, &body[at..])
        }
        _ => body,
    };
    Ok(format!("<?xml version=\"1.0\"?>\n{body}\n"))
}

/// A ParaView data collection (`.pvd`): the list of frame files and their times.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Pvd {
    entries: Vec<(f64, String)>,
}

impl Pvd {
    /// An empty collection.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a frame at simulated time `time`, with its file path relative to the `.pvd` file's
    /// directory (use `/` as separator).
    pub fn push(&mut self, time: f64, relative_file: String) {
        self.entries.push((time, relative_file));
    }

    /// The frames pushed so far, as `(time, relative_file)`.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no frame has been pushed.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Writes the collection to `path` atomically.
    ///
    /// Rewriting it after every frame keeps a valid `.pvd` on disk while a run progresses.
    ///
    /// # Errors
    ///
    /// Any I/O error (see [`write_atomic_string`]).
    pub fn write(&self, path: &Path) -> io::Result<()> {
        write_atomic_string(path, &self.to_xml())
    }

    /// The `.pvd` document text.
    fn to_xml(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n\
             \x20 <Collection>\n",
        );
        for (time, file) in &self.entries {
            writeln!(
                s,
                "    <DataSet timestep=\"{time}\" group=\"\" part=\"0\" file=\"{}\"/>",
                xml_escape(file)
            )
            .expect("writing to a String cannot fail");
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }
}

/// Escapes a string for use inside a double-quoted XML attribute.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::atomic::test_dir::TestDir;
    use super::*;
    use vtkio::model::{DataArray, ElementType, IOBuffer, Piece};

    struct Owned {
        x: Vec<f64>,
        z: Vec<f64>,
        vx: Vec<f64>,
        vz: Vec<f64>,
        rho: Vec<f64>,
        p: Vec<f64>,
        phase: Vec<u8>,
        kind: Vec<u8>,
        id: Vec<u32>,
        body: Vec<u16>,
    }

    impl Owned {
        fn sample() -> Self {
            Owned {
                x: vec![0.0, 0.1, 0.2, 0.3, 1.0 / 3.0],
                z: vec![1.0, 1.1, 1.2, -0.5, 0.7],
                vx: vec![0.5, -0.5, 0.0, 1e-9, 2.0],
                vz: vec![-1.0, 0.25, 3.0, 0.0, -2.0],
                rho: vec![1000.0, 1000.5, 999.25, 900.0, 1000.0 + 1e-10],
                p: vec![0.0, 12.5, -3.0, 100.0, 7.0],
                phase: vec![0, 0, 1, 1, 0],
                kind: vec![0, 0, 0, 0, 1],
                id: vec![10, 11, 12, 13, 4_000_000_000],
                body: vec![0, 0, 0, 0, 2],
            }
        }

        fn frame(&self) -> Frame<'_> {
            Frame {
                x: &self.x,
                z: &self.z,
                vx: &self.vx,
                vz: &self.vz,
                rho: &self.rho,
                p: &self.p,
                phase: &self.phase,
                kind: &self.kind,
                id: &self.id,
                body: &self.body,
                extra: &[],
            }
        }
    }

    fn read_piece(path: &Path) -> UnstructuredGridPiece {
        let vtk = Vtk::import(path).expect("vtkio parses our file");
        match vtk.data {
            DataSet::UnstructuredGrid { mut pieces, .. } => {
                assert_eq!(pieces.len(), 1);
                match pieces.remove(0) {
                    Piece::Inline(p) => *p,
                    other => panic!("unexpected piece {other:?}"),
                }
            }
            other => panic!("unexpected data set {other:?}"),
        }
    }

    fn point_array<'a>(piece: &'a UnstructuredGridPiece, name: &str) -> &'a DataArray {
        piece
            .data
            .point
            .iter()
            .find_map(|a| match a {
                Attribute::DataArray(d) if d.name == name => Some(d),
                _ => None,
            })
            .unwrap_or_else(|| panic!("no point array {name}"))
    }

    #[test]
    fn vtu_round_trips_through_vtkio() {
        let dir = TestDir::new("vtu");
        let path = dir.path().join("frames").join("frame_000003.vtu");
        let o = Owned::sample();
        write_vtu(&path, &o.frame(), 0.125).unwrap();

        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("<?xml"));
        assert!(text.contains("type=\"UnstructuredGrid\""));
        assert!(text.contains(
            "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" \
             format=\"ascii\">0.125</DataArray></FieldData>"
        ));
        assert!(text.contains("format=\"binary\""));

        let piece = read_piece(&path);
        assert_eq!(piece.num_points(), 5);
        assert_eq!(piece.cells.num_cells(), 5);
        assert!(piece.cells.types.iter().all(|t| *t == CellType::Vertex));

        let pts: Vec<f64> = piece.points.cast_into().unwrap();
        assert_eq!(&pts[..6], &[0.0, 1.0, 0.0, 0.1, 1.1, 0.0]);
        assert_eq!(pts[12], 1.0 / 3.0);
        assert_eq!(pts[13], 0.7);
        assert_eq!(pts[14], 0.0);

        let rho = point_array(&piece, "density");
        assert_eq!(rho.data, IOBuffer::F64(o.rho.clone()));

        let vel = point_array(&piece, "velocity");
        assert_eq!(vel.elem, ElementType::Vectors);
        let vel: Vec<f64> = vel.data.cast_into().unwrap();
        assert_eq!(&vel[..6], &[0.5, -1.0, 0.0, -0.5, 0.25, 0.0]);

        assert_eq!(
            point_array(&piece, "pressure").data,
            IOBuffer::F64(o.p.clone())
        );
        assert_eq!(
            point_array(&piece, "phase").data,
            IOBuffer::U8(o.phase.clone())
        );
        assert_eq!(
            point_array(&piece, "kind").data,
            IOBuffer::U8(o.kind.clone())
        );
        assert_eq!(point_array(&piece, "id").data, IOBuffer::U32(o.id.clone()));
        assert_eq!(
            point_array(&piece, "body").data,
            IOBuffer::U16(o.body.clone())
        );

        // No temporary file is left behind.
        assert_eq!(
            std::fs::read_dir(path.parent().unwrap()).unwrap().count(),
            1
        );
    }

    #[test]
    fn empty_frame_is_valid() {
        let dir = TestDir::new("vtu-empty");
        let path = dir.path().join("empty.vtu");
        let frame = Frame {
            x: &[],
            z: &[],
            vx: &[],
            vz: &[],
            rho: &[],
            p: &[],
            phase: &[],
            kind: &[],
            id: &[],
            body: &[],
            extra: &[],
        };
        write_vtu(&path, &frame, 0.0).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("NumberOfPoints=\"0\""), "{text}");
        assert_eq!(read_piece(&path).num_points(), 0);
    }

    #[test]
    fn non_finite_time_omits_time_value() {
        let o = Owned::sample();
        let text = vtu_string(&o.frame(), f64::NAN).unwrap();
        assert!(!text.contains("TimeValue"));
    }

    #[test]
    fn mismatched_lengths_are_rejected() {
        let dir = TestDir::new("vtu-bad");
        let mut o = Owned::sample();
        o.p.pop();
        let path = dir.path().join("bad.vtu");
        let err = write_vtu(&path, &o.frame(), 0.0).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        assert!(err.to_string().contains("`p`"), "{err}");
        assert!(!path.exists());
    }

    #[test]
    fn pvd_lists_frames() {
        let dir = TestDir::new("pvd");
        let path = dir.path().join("run.pvd");
        let mut pvd = Pvd::new();
        assert!(pvd.is_empty());
        pvd.push(0.0, "frames/frame_000000.vtu".to_string());
        pvd.push(0.05, "frames/frame_000001.vtu".to_string());
        pvd.push(0.1, "odd&name\".vtu".to_string());
        assert_eq!(pvd.len(), 3);
        pvd.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n\
             \x20 <Collection>\n\
             \x20   <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"frames/frame_000000.vtu\"/>\n\
             \x20   <DataSet timestep=\"0.05\" group=\"\" part=\"0\" file=\"frames/frame_000001.vtu\"/>\n\
             \x20   <DataSet timestep=\"0.1\" group=\"\" part=\"0\" file=\"odd&amp;name&quot;.vtu\"/>\n\
             \x20 </Collection>\n\
             </VTKFile>\n"
        );
        assert_eq!(
            pvd.entries()[1],
            (0.05, "frames/frame_000001.vtu".to_string())
        );
    }
}
