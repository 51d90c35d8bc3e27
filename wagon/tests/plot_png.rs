//! `plot::lines` writes a PNG file that is not blank.

use studies::plot::{lines, PlotSpec, Series};

#[test]
fn a_png_with_two_series_is_written() {
    let dir = std::env::temp_dir().join(format!("wagon-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("loops.png");
    // Hysteresis-like loops: an ellipse and a sheared ellipse.
    let phase: Vec<f64> = (0..=400)
        .map(|i| i as f64 * std::f64::consts::TAU / 400.0)
        .collect();
    let x: Vec<f64> = phase.iter().map(|p| 5.0 * p.sin()).collect();
    let y1: Vec<f64> = phase.iter().map(|p| 20.0 * p.cos()).collect();
    let y2: Vec<f64> = phase
        .iter()
        .map(|p| 10.0 * p.cos() + 3.0 * p.sin())
        .collect();
    lines(
        &path,
        &PlotSpec {
            title: "Vertical force against bolster displacement",
            x_label: "bolster displacement [mm]",
            y_label: "vertical force [kN]",
            series: &[
                Series {
                    name: "Kc = 58 MN/m",
                    x: &x,
                    y: &y1,
                },
                Series {
                    name: "Kc = 165.8 MN/m",
                    x: &x,
                    y: &y2,
                },
            ],
        },
    )
    .unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    // A blank 1200 x 800 white PNG compresses to a few kB; text and lines
    // make it several times larger.
    assert!(bytes.len() > 20_000, "only {} bytes", bytes.len());
    // It decodes to the plot's size in 8-bit RGB, and not every pixel is
    // the white background.
    let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
        .read_info()
        .expect("a PNG header");
    let mut pixels = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut pixels).expect("the image decodes");
    assert_eq!((frame.width, frame.height), (1200, 800));
    assert_eq!(
        (frame.color_type, frame.bit_depth),
        (png::ColorType::Rgb, png::BitDepth::Eight)
    );
    let drawn = pixels[..frame.buffer_size()]
        .chunks(3)
        .filter(|p| p != &[255, 255, 255])
        .count();
    assert!(drawn > 10_000, "only {drawn} pixels are not white");
    if std::env::var_os("WAGON_KEEP_PLOT").is_none() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
