//! Tests of the IES LM-63 parser: versions and multipliers, the number
//! stream, TILT, symmetry unfolding and the errors' lines and causes.

use super::*;

fn parse(s: &str) -> Result<PhotometricFile, SceneError> {
    parse_ies(Path::new("t.ies"), s.as_bytes())
}

const SYM: &str = "IESNA:LM-63-2002\n[TEST] t\nTILT=NONE\n1 1000 2 3 1 1 2 0 0 0\n0.5 1 10\n0 45 90\n0\n100 50 0\n";

#[test]
fn symmetric_file_applies_multiplier_and_ballast() {
    let f = parse(SYM).unwrap();
    assert!(f.is_symmetric());
    assert_eq!(f.gamma_deg, vec![0.0, 45.0, 90.0]);
    assert_eq!(f.candela, vec![vec![100.0, 50.0, 0.0]]);
    assert_eq!(f.header_lumens, Some(1000.0));
}

#[test]
fn file_generation_type_of_2019_is_not_a_multiplier() {
    let f = parse(
        &SYM.replace("IESNA:LM-63-2002", "IES:LM-63-2019")
            .replace("0.5 1 10", "1 1.10001 10"),
    )
    .unwrap();
    assert_eq!(f.candela[0][0], 200.0);
    let old = parse(
        &SYM.replace("IESNA:LM-63-2002\n", "")
            .replace("0.5 1 10", "1 0.5 10"),
    )
    .unwrap();
    assert_eq!(old.version, "LM-63-1986");
    assert_eq!(
        old.candela[0][0], 100.0,
        "1986 ballast-lamp factor multiplies"
    );
    let v91 = parse(
        &SYM.replace("IESNA:LM-63-2002", "IESNA91")
            .replace("0.5 1 10", "1 0.5 10"),
    )
    .unwrap();
    assert_eq!(
        v91.candela[0][0], 100.0,
        "1991 ballast-lamp factor multiplies"
    );
    let v95 = parse(
        &SYM.replace("IESNA:LM-63-2002", "IESNA:LM-63-1995")
            .replace("0.5 1 10", "1 0.5 10"),
    )
    .unwrap();
    assert_eq!(
        v95.candela[0][0], 200.0,
        "1995: the slot is 'future use', not a multiplier"
    );
}

#[test]
fn comma_separated_and_wrapped_numbers_are_one_stream() {
    let f =
        parse("IESNA:LM-63-1995\nTILT=NONE\n1,-1,1,3\n1 1 2 0 0 0 1 1 10 0\n45\n90,0,10\n20 30\n")
            .unwrap();
    assert_eq!(f.header_lumens, None);
    assert_eq!(f.candela, vec![vec![10.0, 20.0, 30.0]]);
}

#[test]
fn tilt_include_is_read() {
    let f = parse("IESNA:LM-63-2002\nTILT=INCLUDE\n1\n3\n0 45 90\n1 0.9\n0.8\n1 1000 1 2 1 1 2 0 0 0 1 1 5\n0 90 0 1 0\n").unwrap();
    let t = f.tilt.unwrap();
    assert_eq!(t.angles_deg, vec![0.0, 45.0, 90.0]);
    assert_eq!(t.factors, vec![1.0, 0.9, 0.8]);
}

#[test]
fn half_symmetry_unfolds_about_c0_c180() {
    let f = parse("IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 3 1 2 0 0 0\n1 1 1\n0 90\n0 90 180\n10 1\n20 2\n30 3\n").unwrap();
    assert_eq!(f.c_deg, vec![0.0, 90.0, 180.0, 270.0]);
    let at = |c: usize| f.candela[c][1];
    assert_eq!([at(0), at(1), at(2), at(3)], [1.0, 2.0, 3.0, 2.0]);
}

#[test]
fn ninety_to_270_symmetry_mirrors_across_that_plane() {
    let f = parse(
        "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 3 1 2 0 0 0\n1 1 1\n0 90\n90 180 270\n1 0\n2 0\n3 0\n",
    )
    .unwrap();
    assert_eq!(f.c_deg, vec![0.0, 90.0, 180.0, 270.0]);
    let v: Vec<f64> = f.candela.iter().map(|r| r[0]).collect();
    assert_eq!(v, vec![2.0, 1.0, 2.0, 3.0]);
}

#[test]
fn a_label_line_starting_with_tilt_is_not_the_tilt_line() {
    let f = parse(&SYM.replace("IESNA:LM-63-2002\n[TEST] t\n", "Tilted track head\n")).unwrap();
    assert_eq!(f.version, "LM-63-1986");
    assert_eq!(f.candela, vec![vec![100.0, 50.0, 0.0]]);
    assert!(is_tilt_line(" tilt = none") && !is_tilt_line("TILTED") && !is_tilt_line("TIL"));
}

#[test]
fn bad_headers_name_line_and_cause() {
    let e = parse("IESNA:LM-63-2002\nTILT=lamp.tlt\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 2") && e.contains("TILT=INCLUDE"), "{e}");
    let e = parse("IESNA:LM-63-2002\n1 1000\n").unwrap_err().to_string();
    assert!(e.contains("no TILT"), "{e}");
    let e = parse(&SYM.replace("1 1 2 0 0 0", "1 3 2 0 0 0"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("type A"), "{e}");
    let e = parse(&SYM[..SYM.len() - 6]).unwrap_err().to_string();
    assert!(e.contains("truncated"), "{e}");
    let e = parse(&SYM.replace("0 45 90", "0 90 45"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("increase"), "{e}");
    let e = parse(
        &SYM.replace("1 1000 2 3 1", "1 1000 2 1 1")
            .replace("0 45 90\n", "0\n"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("line 4") && e.contains("at least 2"), "{e}");
    let e = parse(&SYM.replace("1 1000 2 3 1", "1 1000 2 999999999 1"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("whole number from 1"), "{e}");
}
