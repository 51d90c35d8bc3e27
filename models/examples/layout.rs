//! How much of each of the wagon's programs the repeated-component search
//! (`codegen::repeat`) turns into kernels, at the emitters' limit of 2000
//! operations per kernel and without one: the figures behind
//! docs/performance.md's note on kernels.
//!
//! Run: `cargo run --release -p models --example layout`

use codegen::repeat::Layout;

fn main() {
    let wagon = codegen::compile_source(vehicle_empty::Wagon::SOURCE).expect("the wagon compiles");
    let mut programs = vec![
        ("law inputs".to_string(), &wagon.law_inputs),
        ("rhs".to_string(), &wagon.rhs),
        ("outputs".to_string(), &wagon.outputs),
    ];
    for (k, stage) in wagon.jacobian.stages.iter().enumerate() {
        programs.push((format!("jacobian stage {k}"), stage));
    }
    for (name, program) in programs {
        for max_kernel_ops in [2000, usize::MAX] {
            let layout = Layout::of(program, max_kernel_ops);
            let in_kernels = layout.kernel_ops_run();
            println!(
                "{name}: {} operations, {} straight-line, {in_kernels} in {} kernels ({})",
                program.n_ops(),
                layout.straight_ops(program),
                layout.kernels().len(),
                if max_kernel_ops == usize::MAX {
                    "kernels of any size".to_string()
                } else {
                    format!("kernels up to {max_kernel_ops} operations")
                },
            );
        }
    }
}
