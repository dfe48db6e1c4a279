use super::*;
use sph_sim::output::atomic::test_dir::TestDir;
use sph_sim::output::vtu::{write_vtu, Frame, Pvd};

/// Particle spacing of the synthetic run.
const DX: f64 = 0.01;

/// A tank `[0, 0.6] × [0, 0.3]`: a floor and two side walls (body 0), water in the left
/// half up to z = 0.15 with an oil layer on top up to 0.18, a small moving body (body 1)
/// floating at the right. Frame `k` shifts the oil right by `k·DX`.
fn synthetic(k: usize) -> Vec<(f64, f64, u8, u8, u16)> {
    let mut p = Vec::new();
    let grid = |a: f64, b: f64| {
        let n = ((b - a) / DX).round() as usize;
        (0..n).map(move |i| a + (i as f64 + 0.5) * DX)
    };
    for x in grid(-0.03, 0.63) {
        for z in grid(-0.03, 0.0) {
            p.push((x, z, 0, 1, 0));
        }
    }
    for z in grid(0.0, 0.3) {
        for x in grid(-0.03, 0.0).chain(grid(0.6, 0.63)) {
            p.push((x, z, 0, 1, 0));
        }
    }
    for x in grid(0.0, 0.3) {
        for z in grid(0.0, 0.15) {
            p.push((x, z, 0, 0, 0));
        }
        for z in grid(0.15, 0.18) {
            p.push((x + k as f64 * DX, z, 1, 0, 0));
        }
    }
    for x in grid(0.5, 0.55) {
        for z in grid(0.02, 0.06) {
            p.push((x, z, 0, 1, 1));
        }
    }
    p
}

fn write_frame(path: &Path, parts: &[(f64, f64, u8, u8, u16)], t: f64) {
    let n = parts.len();
    let x: Vec<f64> = parts.iter().map(|q| q.0).collect();
    let z: Vec<f64> = parts.iter().map(|q| q.1).collect();
    let phase: Vec<u8> = parts.iter().map(|q| q.2).collect();
    let kind: Vec<u8> = parts.iter().map(|q| q.3).collect();
    let body: Vec<u16> = parts.iter().map(|q| q.4).collect();
    let zeros = vec![0.0; n];
    let rho = vec![1000.0; n];
    let id: Vec<u32> = (0..n as u32).collect();
    let frame = Frame {
        x: &x,
        z: &z,
        vx: &zeros,
        vz: &zeros,
        rho: &rho,
        p: &zeros,
        phase: &phase,
        kind: &kind,
        id: &id,
        body: &body,
        extra: &[],
    };
    write_vtu(path, &frame, t).unwrap();
}

/// Writes a two-frame run (t = 0 and 0.5) with an oil.csv into `dir`.
fn synthetic_run(dir: &Path) {
    let mut pvd = Pvd::new();
    for (k, t) in [(0, 0.0), (1, 0.5)] {
        let name = format!("vtu/particles_{k:05}.vtu");
        write_frame(&dir.join(&name), &synthetic(k), t);
        pvd.push(t, name);
    }
    pvd.write(&dir.join("particles.pvd")).unwrap();
    fs::write(
        dir.join("oil.csv"),
        "t,g1_passed_percent,g1_passed_count,g1_inside\n0,0,0,0\n1,50,10,3\n",
    )
    .unwrap();
    fs::write(dir.join("summary.json"), "{\"case\": \"tiny-tank\"}").unwrap();
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

fn pixel(buf: &[u8], w: u32, (x, y): (f64, f64)) -> [u8; 3] {
    let at = 3 * (y as usize * w as usize + x as usize);
    [buf[at], buf[at + 1], buf[at + 2]]
}

#[test]
fn renders_pngs_and_gif() {
    let dir = TestDir::new("render");
    synthetic_run(dir.path());
    // A stale frame from an earlier, longer render is removed.
    fs::create_dir_all(dir.path().join("render")).unwrap();
    fs::write(dir.path().join("render/frame_00007.png"), b"old").unwrap();

    let opts = RenderOptions {
        width: 400,
        ..RenderOptions::default()
    };
    let report = render(dir.path(), &opts).unwrap();
    let (w, h) = report.size;
    assert_eq!(w, 400);
    // The view is about 0.68 × 0.35 m (with margins), plus the header band.
    assert!(h > 200 && h < 300, "height {h}");
    assert_eq!(report.pngs.len(), 2);
    for (i, png) in report.pngs.iter().enumerate() {
        assert_eq!(png, &dir.path().join(format!("render/frame_{i:05}.png")));
        assert_eq!(png_size(png), (w, h));
    }
    let gif = report.gif.clone().unwrap();
    assert_eq!(gif, dir.path().join("render/animation.gif"));
    let bytes = fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    let le = |at: usize| u32::from(u16::from_le_bytes([bytes[at], bytes[at + 1]]));
    assert_eq!((le(6), le(8)), (w, h));
    assert_eq!(*bytes.last().unwrap(), 0x3b, "GIF trailer");

    let mut names: Vec<String> = fs::read_dir(dir.path().join("render"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["animation.gif", "frame_00000.png", "frame_00001.png"],
        "no temporary or stale file is left"
    );

    // Every other frame, no GIF.
    let opts = RenderOptions {
        width: 400,
        every: 2,
        gif: false,
        ..RenderOptions::default()
    };
    let report = render(dir.path(), &opts).unwrap();
    assert_eq!(report.pngs.len(), 1);
    assert_eq!(report.gif, None);
    assert!(!dir.path().join("render/frame_00001.png").exists());
}

#[test]
fn frame_pixels_show_the_particles() {
    let dir = TestDir::new("render-pixels");
    synthetic_run(dir.path());
    let frame0 = read_particles(&dir.path().join("vtu/particles_00000.vtu")).unwrap();
    let view = View::new(&frame0, 600, 2, true).unwrap();
    assert!(
        (view.side - SIZE * DX * view.scale).abs() < 1e-6,
        "side {}",
        view.side
    );
    let oil = OilShare::read(&dir.path().join("oil.csv"))
        .unwrap()
        .unwrap();
    let header = Header {
        case: "tiny-tank",
        t: 0.5,
        oil: Some((&oil.gate, oil.at(0.5))),
        lines: &[],
    };
    assert_eq!(header.lines(2)[1], "t = 0.50 s     oil past g1: 25.0 %");
    let buf = draw_frame(&frame0, &view, &header).unwrap();
    assert_eq!(buf.len(), 3 * 600 * view.height as usize);

    let water = pixel(&buf, 600, view.to_px(0.105, 0.075));
    assert!(
        water[2] > 150 && water[2] > water[0] + 60 && water[2] > water[1] + 30,
        "water pixel {water:?}"
    );
    assert_eq!(pixel(&buf, 600, view.to_px(0.105, 0.165)), OIL);
    assert_eq!(pixel(&buf, 600, view.to_px(0.3, -0.015)), WALL);
    assert_eq!(pixel(&buf, 600, view.to_px(0.525, 0.04)), MOVING);
    assert_eq!(pixel(&buf, 600, view.to_px(0.45, 0.2)), BACKGROUND);
    // Some text is drawn in the header band.
    let band = &buf[..3 * 600 * view.header as usize];
    assert!(band
        .chunks_exact(3)
        .any(|p| p[0] < 100 && p[1] < 100 && p[2] < 100));
}

#[test]
fn oil_share_is_interpolated_and_clamped() {
    let oil = OilShare {
        gate: "g".to_string(),
        rows: vec![(0.0, 0.0), (1.0, 10.0), (2.0, 40.0)],
    };
    assert_eq!(oil.at(-1.0), 0.0);
    assert_eq!(oil.at(0.5), 5.0);
    assert_eq!(oil.at(1.0), 10.0);
    assert_eq!(oil.at(1.5), 25.0);
    assert_eq!(oil.at(3.0), 40.0);
}

#[test]
fn pvd_entries_are_parsed() {
    let dir = TestDir::new("render-pvd");
    let mut pvd = Pvd::new();
    pvd.push(0.0, "vtu/a.vtu".to_string());
    pvd.push(0.25, "odd&name.vtu".to_string());
    let path = dir.path().join("particles.pvd");
    pvd.write(&path).unwrap();
    assert_eq!(
        read_pvd(&path).unwrap(),
        vec![
            (0.0, dir.path().join("vtu/a.vtu")),
            (0.25, dir.path().join("odd&name.vtu")),
        ]
    );
}

#[test]
fn missing_pvd_is_a_clear_error() {
    let dir = TestDir::new("render-nopvd");
    let err = render(dir.path(), &RenderOptions::default()).unwrap_err();
    let msg = format!("{err:#}");
    assert!(msg.contains("particles.pvd not found"), "{msg}");
    assert!(!dir.path().join("render").exists());
}

#[test]
fn unreadable_or_incomplete_vtu_is_a_clear_error() {
    let dir = TestDir::new("render-badvtu");
    synthetic_run(dir.path());
    let vtu = dir.path().join("vtu/particles_00000.vtu");

    let text = fs::read_to_string(&vtu).unwrap();
    fs::write(&vtu, text.replace("Name=\"phase\"", "Name=\"colour\"")).unwrap();
    let msg = format!(
        "{:#}",
        render(dir.path(), &RenderOptions::default()).unwrap_err()
    );
    assert!(msg.contains("particles_00000.vtu"), "{msg}");
    assert!(msg.contains("`phase` is missing"), "{msg}");

    fs::write(&vtu, "not xml at all").unwrap();
    let msg = format!(
        "{:#}",
        render(dir.path(), &RenderOptions::default()).unwrap_err()
    );
    assert!(msg.contains("reading particle frame"), "{msg}");
    assert!(msg.contains("particles_00000.vtu"), "{msg}");
}

#[test]
fn case_name_falls_back_to_the_folder_name() {
    let dir = TestDir::new("render-name");
    let expected = dir
        .path()
        .file_name()
        .unwrap()
        .to_string_lossy()
        .into_owned();
    assert_eq!(case_name(dir.path()), expected);
    fs::write(dir.path().join("summary.json"), "{\"case\": \"beach\"}").unwrap();
    assert_eq!(case_name(dir.path()), "beach");
}

#[test]
fn mooring_lines_are_read_and_drawn_over_the_particles() {
    let dir = TestDir::new("render-lines");
    synthetic_run(dir.path());
    // two samples of one line of two points, from (0.45, 0.25) to (0.55, 0.25) then lower
    std::fs::write(
        dir.path().join("lines.csv"),
        "t,boom_line0_x0,boom_line0_z0,boom_line0_x1,boom_line0_z1\n\
         0,0.45,0.25,0.55,0.25\n\
         1,0.45,0.20,0.55,0.20\n",
    )
    .unwrap();
    let lines = LineShapes::read(&dir.path().join("lines.csv"))
        .unwrap()
        .unwrap();
    assert_eq!(lines.at(0.2), &[vec![(0.45, 0.25), (0.55, 0.25)]]);
    assert_eq!(lines.at(0.9)[0][0], (0.45, 0.20));
    assert_eq!(lines.at(7.0)[0][0], (0.45, 0.20));
    let frame0 = read_particles(&dir.path().join("vtu/particles_00000.vtu")).unwrap();
    let view = View::new(&frame0, 600, 2, false).unwrap();
    let header = Header {
        case: "tiny-tank",
        t: 0.0,
        oil: None,
        lines: lines.at(0.0),
    };
    let buf = draw_frame(&frame0, &view, &header).unwrap();
    assert_eq!(pixel(&buf, 600, view.to_px(0.5, 0.25)), [20, 20, 20]);
    assert_eq!(pixel(&buf, 600, view.to_px(0.5, 0.20)), BACKGROUND);
    // a table of another shape is refused with its name
    std::fs::write(dir.path().join("lines.csv"), "t,a_y0\n0,1\n").unwrap();
    let err = LineShapes::read(&dir.path().join("lines.csv")).unwrap_err();
    assert!(format!("{err:#}").contains("lines.csv"), "{err:#}");
}
