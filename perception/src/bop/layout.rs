//! File and folder names of the BOP layout (ARCHITECTURE.md, Contracts).

pub(crate) const SCENE_CAMERA: &str = "scene_camera.json";
pub(crate) const SCENE_GT: &str = "scene_gt.json";
pub(crate) const SCENE_GT_INFO: &str = "scene_gt_info.json";

/// Six digits: scene 2 lives in `000002/`.
pub fn scene_dir_name(scene_id: u32) -> String {
    format!("{scene_id:06}")
}

/// `000003.png` for image 3.
pub fn image_file_name(im_id: u32) -> String {
    format!("{im_id:06}.png")
}

/// `000003_000001.png` for image 3, GT instance 1.
pub fn mask_file_name(im_id: u32, gt_id: usize) -> String {
    format!("{im_id:06}_{gt_id:06}.png")
}
