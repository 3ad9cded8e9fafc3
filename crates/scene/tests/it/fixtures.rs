//! The committed fixtures and assets are exactly what the generator makes.

use crate::generate::all_files;

#[test]
fn fixtures_are_up_to_date() {
    let bless = std::env::var_os("SCANLUX_BLESS").is_some();
    for (path, bytes) in all_files() {
        if bless {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &bytes).unwrap();
            continue;
        }
        let on_disk = std::fs::read(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; run with SCANLUX_BLESS=1 to generate",
                path.display()
            )
        });
        assert!(
            on_disk == bytes,
            "{} differs from the generator; run with SCANLUX_BLESS=1",
            path.display()
        );
    }
}
