//! The engine at the wagon's size: 19 free rigid bodies with Cardan-angle
//! rotations (6 coordinates and 6 speeds each, 228 states), 8 points on each
//! (152 points), the positions and velocities of the points and their
//! Jacobian with respect to all states.
//!
//! Run with `cargo bench -p codegen --bench scaling`. Before the divan
//! timings of the generation phases and of the interpreter, it prints the
//! figures of the whole pipeline: node counts before and after CSE,
//! operations per evaluation, generation time, lines of emitted code, the
//! rustc release compile time of the emitted code, and compiled against
//! interpreted evaluation time, measured in the same run. The split size of
//! the emitted functions is `SCALING_MAX_OPS` (default 2000); with
//! `SCALING_KEEP` set, the emitted code and its binary are kept for study;
//! `SCALING_RUSTFLAGS` adds flags to the rustc call (e.g.
//! `-C target-cpu=x86-64-v3`).
//!
//! The size of the compiled function's machine code is printed too (read
//! with `nm` where it is installed): the evaluation is straight-line code
//! far larger than the L1 instruction cache, so its time follows its size
//! more than its instruction mix.

use std::hint::black_box;
use std::process::Command;
use std::time::{Duration, Instant};

use codegen::diff::jacobian;
use codegen::emit::emit_function;
use codegen::expr::{ExprId, Graph};
use codegen::program::{tree_node_count, Program};
use codegen::repeat::Layout;

const BODIES: usize = 19;
const POINTS_PER_BODY: usize = 8;
const COORDINATES: usize = 6 * BODIES;
const STATES: usize = 2 * COORDINATES;
const PARAMS: usize = 3 * BODIES * POINTS_PER_BODY + 1;

/// 3x3 matrix product in the graph.
fn matmul(g: &mut Graph, a: &[[ExprId; 3]; 3], b: &[[ExprId; 3]; 3]) -> [[ExprId; 3]; 3] {
    let mut m = a.to_owned();
    for (i, row) in m.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let column = [b[0][j], b[1][j], b[2][j]];
            *entry = g.dot(&a[i], &column);
        }
    }
    m
}

fn matvec(g: &mut Graph, a: &[[ExprId; 3]; 3], v: &[ExprId; 3]) -> [ExprId; 3] {
    [g.dot(&a[0], v), g.dot(&a[1], v), g.dot(&a[2], v)]
}

fn cross(g: &mut Graph, a: &[ExprId; 3], b: &[ExprId; 3]) -> [ExprId; 3] {
    let mut c = [a[0]; 3];
    for (i, ci) in c.iter_mut().enumerate() {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let l = g.mul(a[j], b[k]);
        let r = g.mul(a[k], b[j]);
        *ci = g.sub(l, r);
    }
    c
}

/// Elementary rotation about axis `axis` by the angle `q`.
fn rotation(g: &mut Graph, axis: usize, q: ExprId) -> [[ExprId; 3]; 3] {
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    let (c, s) = (g.cos(q), g.sin(q));
    let ns = g.neg(s);
    let mut m = [[zero; 3]; 3];
    let (j, k) = ((axis + 1) % 3, (axis + 2) % 3);
    m[axis][axis] = one;
    m[j][j] = c;
    m[k][k] = c;
    m[j][k] = ns;
    m[k][j] = s;
    m
}

/// The synthetic system: outputs (positions and velocities of all points,
/// then the Jacobian entries) and the number of point outputs. States: body
/// b has coordinates y[6b..6b+6] = (x, y, z, roll, pitch, yaw) relative to
/// a track frame moving at speed p[last] along x, and speeds
/// y[114 + 6b..] = their time derivatives. Points are body-fixed
/// coordinates in p, so nothing folds to constants.
fn wagon_size_system(g: &mut Graph) -> (Vec<ExprId>, usize) {
    let t = g.input(0, 0);
    let speed = g.input(2, PARAMS - 1);
    let track_x = g.mul(speed, t);
    let mut outputs = Vec::new();
    for b in 0..BODIES {
        let q: Vec<ExprId> = (0..6).map(|i| g.input(1, 6 * b + i)).collect();
        let qd: Vec<ExprId> = (0..6)
            .map(|i| g.input(1, COORDINATES + 6 * b + i))
            .collect();
        // Cardan angles: R = Rx(roll) Ry(pitch) Rz(yaw).
        let (rx, ry, rz) = (
            rotation(g, 0, q[3]),
            rotation(g, 1, q[4]),
            rotation(g, 2, q[5]),
        );
        let rxy = matmul(g, &rx, &ry);
        let r = matmul(g, &rxy, &rz);
        // Angular velocity: roll' ex + pitch' Rx ey + yaw' Rx Ry ez.
        let mut omega = [qd[3], g.constant(0.0), g.constant(0.0)];
        for i in 0..3 {
            let pitch_part = g.mul(qd[4], rx[i][1]);
            let yaw_part = g.mul(qd[5], rxy[i][2]);
            let s = g.add(omega[i], pitch_part);
            omega[i] = g.add(s, yaw_part);
        }
        let origin = [g.add(track_x, q[0]), q[1], q[2]];
        let origin_velocity = [g.add(speed, qd[0]), qd[1], qd[2]];
        for k in 0..POINTS_PER_BODY {
            let base = 3 * (b * POINTS_PER_BODY + k);
            let local = [g.input(2, base), g.input(2, base + 1), g.input(2, base + 2)];
            let arm = matvec(g, &r, &local);
            let spin = cross(g, &omega, &arm);
            for i in 0..3 {
                outputs.push(g.add(origin[i], arm[i]));
            }
            for i in 0..3 {
                outputs.push(g.add(origin_velocity[i], spin[i]));
            }
        }
    }
    let n_points = outputs.len();
    let states: Vec<ExprId> = (0..STATES).map(|i| g.input(1, i)).collect();
    let entries = jacobian(g, &outputs, &states);
    outputs.extend(entries.iter().map(|e| e.2));
    (outputs, n_points)
}

fn inputs() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    // Deterministic, moderate values: small angles and rates, points within 2 m.
    let wave = |i: usize, scale: f64| scale * ((i as f64 * 0.754_877_666).fract() - 0.5);
    let y = (0..STATES).map(|i| wave(i, 0.2)).collect();
    let p = (0..PARAMS)
        .map(|i| {
            if i + 1 == PARAMS {
                27.8
            } else {
                wave(i + 7, 4.0)
            }
        })
        .collect();
    (vec![0.35], y, p)
}

fn max_ops() -> usize {
    std::env::var("SCALING_MAX_OPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000)
}

/// Fastest of `reps` batches of `n` calls of `f`, per call. Batches of about
/// a millisecond and the minimum keep out the time the process is not
/// scheduled on a loaded machine; the compiled code is timed the same way.
fn time_per_call(reps: usize, n: usize, mut f: impl FnMut()) -> Duration {
    (0..reps)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..n {
                f();
            }
            start.elapsed() / n as u32
        })
        .min()
        .expect("at least one batch")
}

/// The emitted function with a `main` that times it the way the
/// interpreter is timed here (fastest of 201 batches of 100 calls), and
/// prints the time per call and a checksum of the outputs.
fn timing_program(function: &str, n_outputs: usize, scratch: usize) -> String {
    let (t, y, p) = inputs();
    format!(
        "{function}\n\
         fn main() {{\n\
             let t: Vec<f64> = vec!{t:?};\n\
             let y: Vec<f64> = vec!{y:?};\n\
             let p: Vec<f64> = vec!{p:?};\n\
             let mut out = vec![0.0; {n_outputs}];\n\
             let mut scratch = vec![0.0; {scratch}];\n\
             let mut fastest = f64::INFINITY;\n\
             for _ in 0..201 {{\n\
                 let start = std::time::Instant::now();\n\
                 for _ in 0..100 {{\n\
                     wagon(std::hint::black_box(&t), std::hint::black_box(&y), &p, &mut out, &mut scratch);\n\
                     std::hint::black_box(&mut out);\n\
                 }}\n\
                 fastest = fastest.min(start.elapsed().as_secs_f64() / 100.0);\n\
             }}\n\
             let checksum: f64 = out.iter().sum();\n\
             println!(\"{{:e}} {{:e}}\", fastest, checksum);\n\
         }}\n"
    )
}

fn report() {
    let max_ops = max_ops();
    let start = Instant::now();
    let mut g = Graph::new();
    let (outputs, n_points) = wagon_size_system(&mut g);
    let built = start.elapsed();
    let program = Program::compile(&g, &outputs);
    let scheduled = start.elapsed();
    let tokens = emit_function(&program, "wagon", &["t", "y", "p"], max_ops);
    let emitted = start.elapsed();
    let file = syn::parse2::<syn::File>(tokens).expect("emitted code parses");
    let code = prettyplease::unparse(&file);
    let printed = start.elapsed();

    let layout = Layout::of(&program, max_ops);
    let kernel_ops: usize = layout.kernels().iter().map(|k| k.n_ops()).sum();
    let instances: usize = layout.kernels().iter().map(|k| k.n_instances()).sum();
    // docs/results.md's table (`wagon figures --bench`), one row at a time.
    println!("| figure | value |\n|---|---|");
    let row = |figure: &str, value: String| println!("| {figure} | {value} |");
    row(
        "system",
        format!("{BODIES} bodies, {} points, {STATES} states", n_points / 6),
    );
    row(
        "outputs",
        format!(
            "{n_points} point positions/velocities + {} Jacobian entries",
            outputs.len() - n_points
        ),
    );
    row(
        "nodes as trees (before CSE) / shared graph nodes",
        format!("{:.3e} / {}", tree_node_count(&g, &outputs), g.len()),
    );
    row(
        "operations per evaluation after CSE",
        format!(
            "{} ({} scratch slots)",
            program.n_ops(),
            program.scratch_len()
        ),
    );
    row(
        "repeated components",
        format!(
            "kernels: {} of {kernel_ops} operations in all, called {instances} times ({} operations evaluated); straight-line: {} operations",
            layout.kernels().len(),
            layout.kernel_ops_run(),
            layout.straight_ops(&program)
        ),
    );
    row(
        "generate (graph + Jacobian, schedule, tokens, prettyplease)",
        format!(
            "{:.3} s ({:.3} + {:.3} + {:.3} + {:.3} s)",
            printed.as_secs_f64(),
            built.as_secs_f64(),
            (scheduled - built).as_secs_f64(),
            (emitted - scheduled).as_secs_f64(),
            (printed - emitted).as_secs_f64()
        ),
    );

    let (t, y, p) = inputs();
    let mut out = vec![0.0; program.n_outputs()];
    let mut scratch = vec![0.0; program.scratch_len()];
    let interpreted = time_per_call(201, 10, || {
        program.eval_with_scratch(&[black_box(&t), black_box(&y), &p], &mut out, &mut scratch);
        black_box(&mut out);
    });
    let checksum: f64 = out.iter().sum();

    let dir = std::env::temp_dir().join(format!("codegen-scaling-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create temporary directory");
    let source = dir.join("wagon.rs");
    std::fs::write(
        &source,
        timing_program(&code, program.n_outputs(), program.scratch_len()),
    )
    .expect("write emitted code");
    let binary = dir.join("wagon");
    let extra_flags = std::env::var("SCALING_RUSTFLAGS").unwrap_or_default();
    let compile_start = Instant::now();
    let status = Command::new("rustc")
        .args(["--edition", "2021", "-C", "opt-level=3"])
        .args(extra_flags.split_whitespace())
        .arg("-o")
        .arg(&binary)
        .arg(&source)
        .status()
        .expect("run rustc");
    let compile = compile_start.elapsed();
    assert!(status.success(), "rustc failed on {}", source.display());
    let machine_code = machine_code_bytes(&binary).map_or("nm not installed".to_string(), |b| {
        format!("{:.0} KB of machine code", b as f64 / 1e3)
    });
    row(
        "emitted code",
        format!(
            "{} lines, split at {max_ops} operations per function; {machine_code}",
            code.lines().count()
        ),
    );
    row(
        &format!(
            "rustc -C opt-level=3{}{extra_flags} of the emitted code",
            if extra_flags.is_empty() { "" } else { " " }
        ),
        format!("{:.2} s", compile.as_secs_f64()),
    );
    row(
        "generate + compile",
        format!("{:.2} s (target < 60 s)", (printed + compile).as_secs_f64()),
    );
    let run = Command::new(&binary).output().expect("run compiled code");
    let text = String::from_utf8_lossy(&run.stdout);
    let mut fields = text
        .split_whitespace()
        .map(|f| f.parse::<f64>().expect("timing output"));
    let (compiled_seconds, compiled_checksum) = (fields.next().unwrap(), fields.next().unwrap());
    assert!(
        (compiled_checksum - checksum).abs() <= 1e-9 * checksum.abs().max(1.0),
        "compiled checksum {compiled_checksum} differs from the interpreter's {checksum}"
    );
    let interpreted_seconds = interpreted.as_secs_f64();
    row(
        "evaluation: interpreter / compiled",
        format!(
            "{:.1} us / {:.2} us: {:.1}x (target 20x)",
            interpreted_seconds * 1e6,
            compiled_seconds * 1e6,
            interpreted_seconds / compiled_seconds
        ),
    );
    println!();
    if std::env::var_os("SCALING_KEEP").is_some() {
        eprintln!("emitted code kept in {}", dir.display());
    } else {
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// Total code size of the emitted function `wagon`, its parts and kernels in `binary`
/// (the symbols under `wagon::wagon`, mangled `_ZN5wagon5wagon...`; the
/// timing `main` is `_ZN5wagon4main...`), from `nm -S`; None where nm is
/// not installed.
fn machine_code_bytes(binary: &std::path::Path) -> Option<u64> {
    let listing = Command::new("nm").arg("-S").arg(binary).output().ok()?;
    let text = String::from_utf8_lossy(&listing.stdout);
    let total = text
        .lines()
        .filter_map(|line| {
            let mut fields = line.split_whitespace();
            let (_address, size, kind, name) = (
                fields.next()?,
                fields.next()?,
                fields.next()?,
                fields.next()?,
            );
            // Code only (kind t/T), not the kernels' index tables (kind r).
            let emitted = name.starts_with("_ZN5wagon5wagon") && kind.eq_ignore_ascii_case("t");
            emitted.then(|| u64::from_str_radix(size, 16).ok())?
        })
        .sum();
    Some(total)
}

fn main() {
    report();
    divan::main();
}

#[divan::bench(sample_count = 10)]
fn build_and_differentiate() -> Graph {
    let mut g = Graph::new();
    black_box(wagon_size_system(&mut g));
    g
}

#[divan::bench(sample_count = 10)]
fn schedule_and_emit(bencher: divan::Bencher) {
    let mut g = Graph::new();
    let (outputs, _) = wagon_size_system(&mut g);
    bencher.bench_local(|| {
        let program = Program::compile(&g, &outputs);
        emit_function(&program, "wagon", &["t", "y", "p"], max_ops())
    });
}

#[divan::bench(sample_count = 20)]
fn interpreter(bencher: divan::Bencher) {
    let mut g = Graph::new();
    let (outputs, _) = wagon_size_system(&mut g);
    let program = Program::compile(&g, &outputs);
    let (t, y, p) = inputs();
    let mut out = vec![0.0; program.n_outputs()];
    let mut scratch = vec![0.0; program.scratch_len()];
    bencher.bench_local(|| {
        program.eval_with_scratch(&[black_box(&t), black_box(&y), &p], &mut out, &mut scratch);
    });
}
