//! The last stage: the serialised forms of compiler results. Only this module defines
//! output types; the model itself stays free to change.

pub mod graph_doc;
pub mod ldraw_doc;
pub mod model_json;
pub mod plan_doc;
pub mod svg;
pub mod view;
