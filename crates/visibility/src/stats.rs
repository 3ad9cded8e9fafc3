//! Counters of the work culling saved, for a `--stats` report.

use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};

/// What a [`SourcePlan`](crate::SourcePlan) decided and how its queries went.
///
/// Face counts are fixed when the plan is built; query counts grow as the
/// plan is used (from any thread; totals do not depend on the thread count).
/// `Display` prints the `--stats` table; `Serialize` feeds JSON reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct PlanStats {
    /// Faces planned.
    pub faces: u64,
    /// Faces outside a point source's lit cone (I(θ) = 0 toward all of it).
    pub faces_outside_cone: u64,
    /// Faces with the whole source behind (or in) their plane.
    pub faces_source_behind: u64,
    /// Faces wholly behind (or in) an area source's plane.
    pub faces_behind_source: u64,
    /// Faces whose plane splits a linear (or area) source: only the front
    /// part is kept for them.
    pub faces_source_split: u64,
    /// Lit faces with no candidate occluder: they never run a shadow query.
    pub faces_without_occluders: u64,
    /// Faces from which one convex occluder hides the whole source.
    pub faces_in_umbra: u64,
    /// Sum over lit faces of their candidate occluders (convex primitives);
    /// a crowded face (more than a query scans, whose plan stops looking
    /// and keeps no list) counts 49, and an umbra face the candidates looked
    /// at before the one that hides everything.
    pub candidate_occluders: u64,
    /// Visibility queries asked of the plan.
    pub queries: u64,
    /// Queries answered "dark" because their face is unlit.
    pub queries_unlit: u64,
    /// Queries answered "fully visible" because their face has no candidate.
    pub queries_unoccluded: u64,
    /// Queries answered "dark" because their face is in one occluder's umbra.
    pub queries_umbra_face: u64,
    /// Queries found dark by one occluder hiding the whole source (umbra).
    pub queries_umbra: u64,
    /// Queries answered "fully visible" together with the other receivers
    /// of their region (one region test found no occluder near the hull of
    /// region and source).
    pub queries_unoccluded_region: u64,
    /// Queries answered "dark" together with the other receivers of their
    /// region (one occluder hides the source from the whole region).
    pub queries_umbra_region: u64,
    /// Queries that ran the exact interval or polygon computation.
    pub queries_exact: u64,
    /// Queries not on their face's plan (another normal, point not on the
    /// face) and answered by the unplanned path.
    pub queries_fallback: u64,
    /// Region tests over receivers of a tile (`SourcePlan::visible_parts`),
    /// the halves of split tiles included.
    pub region_tests: u64,
    /// Tiles (or halves) split in two because their region test left a
    /// narrowed list too long to scan per receiver.
    pub region_splits: u64,
}

impl PlanStats {
    /// Fraction of queries that needed no shadow computation at all
    /// (unlit, unoccluded or umbra face, unoccluded or umbra region), in
    /// [0, 1] (0 with no queries).
    pub fn fraction_culled(&self) -> f64 {
        if self.queries == 0 {
            0.0
        } else {
            (self.queries_unlit
                + self.queries_unoccluded
                + self.queries_umbra_face
                + self.queries_unoccluded_region
                + self.queries_umbra_region) as f64
                / self.queries as f64
        }
    }

    /// Adds another plan's counts (for totals over sources).
    #[must_use]
    pub fn merged(self, o: Self) -> Self {
        Self {
            faces: self.faces + o.faces,
            faces_outside_cone: self.faces_outside_cone + o.faces_outside_cone,
            faces_source_behind: self.faces_source_behind + o.faces_source_behind,
            faces_behind_source: self.faces_behind_source + o.faces_behind_source,
            faces_source_split: self.faces_source_split + o.faces_source_split,
            faces_without_occluders: self.faces_without_occluders + o.faces_without_occluders,
            faces_in_umbra: self.faces_in_umbra + o.faces_in_umbra,
            candidate_occluders: self.candidate_occluders + o.candidate_occluders,
            queries: self.queries + o.queries,
            queries_unlit: self.queries_unlit + o.queries_unlit,
            queries_unoccluded: self.queries_unoccluded + o.queries_unoccluded,
            queries_umbra_face: self.queries_umbra_face + o.queries_umbra_face,
            queries_umbra: self.queries_umbra + o.queries_umbra,
            queries_unoccluded_region: self.queries_unoccluded_region + o.queries_unoccluded_region,
            queries_umbra_region: self.queries_umbra_region + o.queries_umbra_region,
            queries_exact: self.queries_exact + o.queries_exact,
            queries_fallback: self.queries_fallback + o.queries_fallback,
            region_tests: self.region_tests + o.region_tests,
            region_splits: self.region_splits + o.region_splits,
        }
    }
}

impl fmt::Display for PlanStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "faces planned            {}", self.faces)?;
        writeln!(f, "  outside lit cone       {}", self.faces_outside_cone)?;
        writeln!(f, "  source behind face     {}", self.faces_source_behind)?;
        writeln!(f, "  face behind source     {}", self.faces_behind_source)?;
        writeln!(f, "  source split by plane  {}", self.faces_source_split)?;
        writeln!(
            f,
            "  no candidate occluder  {}",
            self.faces_without_occluders
        )?;
        writeln!(f, "  in one occluder's umbra {}", self.faces_in_umbra)?;
        writeln!(f, "  candidate occluders    {}", self.candidate_occluders)?;
        writeln!(f, "queries                  {}", self.queries)?;
        writeln!(f, "  unlit face             {}", self.queries_unlit)?;
        writeln!(f, "  unoccluded face        {}", self.queries_unoccluded)?;
        writeln!(f, "  umbra face             {}", self.queries_umbra_face)?;
        writeln!(
            f,
            "  unoccluded region      {}",
            self.queries_unoccluded_region
        )?;
        writeln!(f, "  umbra region           {}", self.queries_umbra_region)?;
        writeln!(f, "  umbra (one occluder)   {}", self.queries_umbra)?;
        writeln!(f, "  exact computation      {}", self.queries_exact)?;
        writeln!(f, "  off-plan fallback      {}", self.queries_fallback)?;
        writeln!(f, "culled fraction          {:.4}", self.fraction_culled())?;
        writeln!(f, "region tests of tiles    {}", self.region_tests)?;
        write!(f, "  split in halves        {}", self.region_splits)
    }
}

/// Thread-safe query counters inside a plan.
#[derive(Debug, Default)]
pub(crate) struct QueryCounters {
    pub queries: AtomicU64,
    pub unlit: AtomicU64,
    pub unoccluded: AtomicU64,
    pub umbra: AtomicU64,
    pub exact: AtomicU64,
    pub fallback: AtomicU64,
    pub umbra_face: AtomicU64,
    pub unoccluded_region: AtomicU64,
    pub umbra_region: AtomicU64,
    pub region_tests: AtomicU64,
    pub region_splits: AtomicU64,
}

impl QueryCounters {
    pub fn bump(counter: &AtomicU64) {
        counter.fetch_add(1, Ordering::Relaxed);
    }

    pub fn read(counter: &AtomicU64) -> u64 {
        counter.load(Ordering::Relaxed)
    }
}
