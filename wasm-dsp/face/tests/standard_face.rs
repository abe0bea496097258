//! Properties of the rules on the real standard face (fixtures written by
//! `node scripts/face/write-rig-fixtures.js`), and the native reference output that the Node test
//! `test/face/wasm-native.test.js` compares the wasm build against.

use face::blob::{encode, parse};
use face::{FaceError, Rig, RigInput, VertexLayer};
use glam::Vec3;
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../test/face/fixtures").join(name)
}

/// How the committed face fixtures are made again (after a deliberate change to the face model or
/// the rules); a missing one is a failure, never a reason to skip.
const REGENERATE: &str = "they are committed in test/face/fixtures/; `bash scripts/face/regenerate.sh` writes them all again \
     (rig inputs: `node scripts/face/write-rig-fixtures.js`; native fields: \
     `cd wasm-dsp && FACE_UPDATE_FIXTURES=1 cargo test --release -p face --test standard_face`)";

fn read_fixture(name: &str) -> Vec<u8> {
    let path = fixture(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("fixture {} missing or unreadable ({e}): {REGENERATE}", path.display()))
}

fn load(name: &str) -> RigInput {
    parse(&read_fixture(name)).expect("fixture parses")
}

fn field(rig: &Rig, c: usize) -> Vec<Vec3> {
    let mut out = vec![Vec3::ZERO; rig.vertex_count()];
    rig.field_into(c, &mut out).unwrap();
    out
}

fn inputs() -> Vec<(&'static str, RigInput)> {
    vec![("mouth", load("mouth-rig.bin")), ("au", load("au-rig.bin"))]
}

#[test]
fn marker_vertices_move_exactly_with_their_marker() {
    for (name, input) in inputs() {
        let rig = Rig::new(input.clone()).unwrap();
        assert_eq!(rig.scale(), Vec3::ONE, "standard face has unit scale");
        for c in 0..rig.channel_count() {
            let f = field(&rig, c);
            for (i, &v) in input.markers.iter().enumerate() {
                assert_eq!(f[v as usize], input.displacements[c][i], "{name} channel {c} marker {i} (vertex {v})");
            }
        }
    }
}

#[test]
fn weights_sum_to_one_inside_and_at_most_one_outside() {
    for (name, input) in inputs() {
        let rig = Rig::new(input.clone()).unwrap();
        let (mut inside, mut outside) = (0, 0);
        for (v, w) in rig.weights().iter().enumerate() {
            if input.layers[v] == VertexLayer::Rigid {
                assert_eq!(w.weights, [0.0; 3]);
                continue;
            }
            let s: f32 = w.weights.iter().sum();
            assert!(w.weights.iter().all(|&x| x >= 0.0), "{name} vertex {v}: negative weight {:?}", w.weights);
            if w.inside {
                inside += 1;
                // f64 barycentrics rounded to f32: within a few ulps of 1
                assert!((s - 1.0).abs() < 1e-6, "{name} vertex {v}: weights sum {s}");
            } else {
                outside += 1;
                assert!(s <= 1.0 + 1e-6, "{name} vertex {v}: outside weights sum {s}");
            }
        }
        assert!(inside >= input.markers.len(), "{name}: only {inside} vertices inside the hull");
        assert!(outside > 0, "{name}: the face extends beyond the markers, some vertices must be outside");
    }
}

#[test]
fn fields_are_linear_in_marker_displacements() {
    let mut input = load("mouth-rig.bin");
    let (a, b) = (input.displacements[0].clone(), input.displacements[6].clone());
    let k = -2.5f32;
    input.displacements = vec![a.clone(), b.clone(), a.iter().zip(&b).map(|(x, y)| *x + *y * k).collect()];
    let rig = Rig::new(input).unwrap();
    let (fa, fb, fc) = (field(&rig, 0), field(&rig, 1), field(&rig, 2));
    for v in 0..rig.vertex_count() {
        let expect = fa[v] + fb[v] * k;
        // f32 sums of three products: 1e-5 mm is far below anything visible
        assert!((fc[v] - expect).length() < 1e-5, "vertex {v}: {:?} vs {:?}", fc[v], expect);
    }
}

#[test]
fn outside_hull_displacements_stay_bounded() {
    for (name, input) in inputs() {
        let rig = Rig::new(input.clone()).unwrap();
        for c in 0..rig.channel_count() {
            let max = input.displacements[c].iter().map(|d| d.length()).fold(0.0f32, f32::max);
            let f = field(&rig, c);
            for (v, w) in rig.weights().iter().enumerate() {
                if input.layers[v] != VertexLayer::Rigid && !w.inside {
                    assert!(f[v].length() <= max + 1e-5, "{name} ch {c} vertex {v}: {} > {max}", f[v].length());
                }
            }
        }
    }
}

#[test]
fn rigid_lower_teeth_follow_the_chin_and_upper_teeth_stay() {
    let input = load("mouth-rig.bin");
    let rig = Rig::new(input.clone()).unwrap();
    let jaw = rig.channel_count() - 1; // jaw_y is the 13th mouth parameter
    let f = field(&rig, jaw);
    let chin = input.params.chin_vertex as usize;
    assert!((f[chin].y - 1.0).abs() < 1e-6);
    let (mut lower, mut upper) = (0, 0);
    for (v, d) in f.iter().enumerate() {
        if input.layers[v] != VertexLayer::Rigid {
            continue;
        }
        if input.jaw_weights[v] == 1.0 {
            lower += 1;
            // a linearised rotation about a hinge behind the head: about 1 mm up per mm of chin
            assert!(d.y > 0.8 && d.y < 1.2, "vertex {v}: {d:?}");
        } else if input.jaw_weights[v] == 0.0 {
            upper += 1;
            assert_eq!(*d, Vec3::ZERO, "vertex {v}");
        }
    }
    assert!(lower > 30 && upper > 30, "lower {lower} upper {upper}");
}

#[test]
fn personal_face_scales_displacements_by_face_size() {
    let input = load("mouth-rig.bin");
    let mut wide = input.clone();
    for p in &mut wide.positions {
        p.x *= 1.2;
        p.y *= 0.9;
    }
    let a = Rig::new(input.clone()).unwrap();
    let b = Rig::new(wide).unwrap();
    assert!((b.scale() - Vec3::new(1.2, 0.9, 1.05)).length() < 1e-5, "{:?}", b.scale());
    let corner = 6; // corner_r_x
    let m = input.markers.iter().position(|&v| v == 61).unwrap();
    let fb = field(&b, corner);
    assert!((fb[61].x - 1.2 * input.displacements[corner][m].x).abs() < 1e-5);
    assert_eq!(field(&a, corner)[61].x, input.displacements[corner][m].x);
}

#[test]
fn blob_round_trips_and_rejects_bad_input() {
    let input = load("mouth-rig.bin");
    let bytes = encode(&input);
    assert_eq!(read_fixture("mouth-rig.bin"), bytes, "encode(parse(x)) == x");
    let mut bad = bytes.clone();
    bad[0] = b'X';
    assert!(matches!(parse(&bad), Err(FaceError::BlobMagic { .. })));
    let mut bad = bytes.clone();
    bad[4] = 9;
    assert_eq!(parse(&bad).err(), Some(FaceError::BlobVersion { expected: 1, got: 9 }));
    assert_eq!(parse(&bytes[..bytes.len() - 4]).err().map(|e| e.code()), Some(-2));
    let mut rigid = input.clone();
    rigid.markers[0] = (rigid.positions.len() - 1) as u32; // the last vertex is in the mouth cavity
    assert_eq!(Rig::new(rigid).err().map(|e| e.code()), Some(-8));
    let mut out = vec![Vec3::ZERO; 3];
    let rig = Rig::new(input).unwrap();
    assert_eq!(rig.field_into(0, &mut out).err(), Some(FaceError::BadPointer { expected: rig.vertex_count(), got: 3 }));
    assert_eq!(FaceError::BlobMagic { got: 0 }.to_string(), "rig blob must start with FRIG, got 0x00000000");
}

/// Native reference for the wasm build. The committed file is compared (within 1e-5 mm) unless
/// FACE_UPDATE_FIXTURES=1, which rewrites it (after a deliberate change to the rules). A missing
/// file fails: writing it here would compare the build with itself (issue 17 section 5).
#[test]
fn native_reference_fields() {
    for (name, input) in inputs() {
        let rig = Rig::new(input).unwrap();
        let bytes: Vec<u8> = rig.fields().iter().flat_map(|x| x.to_le_bytes()).collect();
        let file = format!("{name}-fields.native.bin");
        if std::env::var("FACE_UPDATE_FIXTURES").is_ok() {
            std::fs::write(fixture(&file), &bytes).unwrap();
            continue;
        }
        let old = read_fixture(&file);
        assert_eq!(old.len(), bytes.len(), "{name}: field size changed; rerun with FACE_UPDATE_FIXTURES=1");
        let a: Vec<f32> = old.chunks(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
        let b: Vec<f32> = bytes.chunks(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
        let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0f32, f32::max);
        // identical code and inputs; 1e-5 mm allows a last-ulp libm difference between hosts
        assert!(worst <= 1e-5, "{name}: native fields differ from the committed reference by {worst} mm");
    }
}
