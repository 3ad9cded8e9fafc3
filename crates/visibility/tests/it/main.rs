//! Exact shadows and culling against independent oracles: point, linear and
//! area visibility against brute-force ray casts, illuminance against
//! quadrature, plans against the unplanned path, and the analytic edge
//! cases. One test binary; the oracles are in `common`.

mod area_oracle;
mod common;
mod culling;
mod edge_cases;
mod illuminance_oracle;
mod linear_oracle;
mod point_oracle;
