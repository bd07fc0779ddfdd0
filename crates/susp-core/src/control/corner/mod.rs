//! Laws of the multi-corner models ([`crate::plant::MultiCorner`]): one force per corner.

pub mod backstepping;
