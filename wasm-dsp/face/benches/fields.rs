//! Native timing of the per-model set-up: building a rig (projection, Delaunay, weights) and
//! computing all fields, on the standard face fixtures. `cargo bench -p face` (std::time, no
//! criterion: the build is offline). Compare with `node bench/face/face.bench.js` (wasm).

use face::blob::parse;
use face::Rig;
use std::path::PathBuf;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../test/face/fixtures");
    for name in ["mouth", "au"] {
        let bytes = std::fs::read(dir.join(format!("{name}-rig.bin"))).expect("run node scripts/face/write-rig-fixtures.js");
        let input = parse(&bytes).expect("fixture parses");
        let (mut build, mut fields) = (Vec::new(), Vec::new());
        let mut sink = 0.0f32;
        for _ in 0..200 {
            let t0 = Instant::now();
            let rig = Rig::new(input.clone()).expect("rig");
            let t1 = Instant::now();
            let f = rig.fields();
            let t2 = Instant::now();
            sink += f[f.len() / 2];
            build.push((t1 - t0).as_secs_f64() * 1e6);
            fields.push((t2 - t1).as_secs_f64() * 1e6);
        }
        let rig = Rig::new(input.clone()).expect("rig");
        println!(
            "{name}: {} vertices, {} markers ({} Delaunay triangles), {} channels: rig build median {:.1} us, fields median {:.1} us (native, 200 runs){}",
            rig.vertex_count(),
            input.markers.len(),
            rig.marker_triangle_count(),
            rig.channel_count(),
            median(build),
            median(fields),
            if sink.is_nan() { " NaN!" } else { "" }
        );
    }
}
