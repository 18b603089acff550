//! The window's panels. Each draws the part of the app it shows, handed to it, and returns
//! what it asks of the other parts (the app carries that out).

pub mod controller;
pub mod extension_views;
pub mod inspector;
pub mod neural;
pub mod object_editor;
pub mod param_tree;
pub mod plots;
pub mod prompt;
#[cfg(not(target_arch = "wasm32"))]
pub mod remote_robots;
pub mod robots;
pub mod simbar;
pub mod toolbar;
pub mod view_menu;
pub mod world;
