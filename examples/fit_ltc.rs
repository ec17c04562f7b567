//! Fits the area lights' LTC tables to the Phong and Blinn-Phong lobes and writes them to
//! `assets/ltc/{phong,blinn}.txt` (see `shade::lighting::ltc`):
//! `cargo run --release --example fit_ltc`.

use rayon::prelude::*;
use shade::lighting::constants::LTC_SHININESS_NODES;
use shade::lighting::ltc::{Lobe, fit_row, table_text};

fn main() -> std::io::Result<()> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/ltc");
    std::fs::create_dir_all(&dir)?;
    for lobe in [Lobe::Phong, Lobe::Blinn] {
        let rows: Vec<_> = (0..LTC_SHININESS_NODES as usize).into_par_iter().map(|i| fit_row(lobe, i)).collect();
        let worst = rows.iter().flatten().map(|f| f.error).fold(0.0, f64::max);
        let mean = rows.iter().flatten().map(|f| f.error).sum::<f64>() / rows.iter().flatten().count() as f64;
        println!("{lobe:?}: triangular discrimination mean {mean:.4}, worst {worst:.4}");
        std::fs::write(dir.join(lobe.file_name()), table_text(lobe, &rows))?;
    }
    Ok(())
}
