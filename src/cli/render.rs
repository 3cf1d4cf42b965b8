//! `refocus-hdl render SCENE.toml -o RAW.png [--truth DIR]`.

use crate::error::{Error, Result};
use crate::{imageio, scene};
use std::path::{Path, PathBuf};

/// Render a scene (SPEC §7) into the raw micro-image frame a plenoptic camera
/// would record, and optionally the ground truth of every layer.
///
/// Use `--builtin` instead of SCENE for the built-in scene (the paper's camera,
/// two planes in focus at a' = -5 and 5); `--print-builtin` prints its TOML.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scene file (TOML). Image textures are relative to it.
    #[arg(required_unless_present_any = ["builtin", "print_builtin"])]
    pub scene: Option<PathBuf>,
    /// Output PNG: the raw sensor frame (8-bit, gray or RGB).
    #[arg(short, long, required_unless_present = "print_builtin")]
    pub output: Option<PathBuf>,
    /// Also write, into this directory, one ground-truth PNG per layer with an
    /// integer shift (`truth_layerL_shift_+AA.png`: what refocusing at the
    /// layer's shift must give) and its validity mask (`mask_layerL_shift_+AA.png`,
    /// white where the truth holds exactly), and `depth_truth.png`: per output
    /// pixel the index of the front-most layer there (255: none).
    #[arg(long, value_name = "DIR")]
    pub truth: Option<PathBuf>,
    /// Also write the raw sensor image of the scene's `[raw]` camera (8/16-bit
    /// PNG), with `<stem>_white.png` and its exact grid `<stem>_grid.toml` beside it.
    #[arg(long, value_name = "RAW.png")]
    pub raw: Option<PathBuf>,
    /// Render the built-in scene instead of a file.
    #[arg(long, conflicts_with = "scene")]
    pub builtin: bool,
    /// Print the built-in scene's TOML and exit.
    #[arg(long)]
    pub print_builtin: bool,
}

/// `shift_+04` style name of a shift.
pub fn shift_name(a: i64) -> String {
    format!("shift_{a:+03}")
}

pub fn run(args: Args) -> Result<()> {
    if args.print_builtin {
        return crate::output::out(scene::builtin_default());
    }
    let sc = match (&args.scene, args.builtin) {
        (_, true) => scene::default_scene(),
        (Some(p), false) => scene::load_scene(p)?,
        (None, false) => return Err(Error::usage("no scene given")),
    };
    let out = args
        .output
        .as_deref()
        .ok_or_else(|| Error::usage("-o is required"))?;
    crate::output::check_png_path(out)?;
    if let Some(dir) = &args.truth {
        if dir.exists() && !dir.is_dir() {
            return Err(Error::usage(format!(
                "--truth {}: is a file, but a directory is to be written there",
                dir.display()
            )));
        }
        crate::output::check_dir_target(dir, "--truth")?;
    }
    // The scene file and its image textures must survive the outputs.
    let inputs = scene_inputs(&args, &sc);
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    crate::output::check_not_input(out, &inputs)?;
    let r = scene::render(&sc);
    // Encode everything before writing anything.
    let raw = imageio::encode_png(&r.raw)?;
    let mut truth = None;
    // `--raw`: the raw sensor image, its white image and its exact grid.
    let raw_files = match &args.raw {
        Some(p) => scene::raw_camera::output_files(&sc, &r.raw, p)?,
        None => vec![],
    };
    for (p, _) in &raw_files {
        crate::output::check_not_input(p, &inputs)?;
    }
    if let Some(dir) = &args.truth {
        let mut t = crate::output::Tree::new(dir, "--truth");
        for tr in &r.truth {
            let n = format!("layer{}_{}.png", tr.layer, shift_name(tr.shift));
            t.add(format!("truth_{n}"), imageio::encode_png(&tr.frame)?);
            t.add(format!("mask_{n}"), imageio::encode_png(&tr.mask_frame())?);
        }
        t.add(
            "depth_truth.png".to_string(),
            imageio::encode_png(&scene::truth::depth_layers_frame(&sc))?,
        );
        t.validate()?;
        for p in t.paths() {
            crate::output::check_not_input(&p, &inputs)?;
        }
        truth = Some(t);
    }
    // The ground truth is complete before the raw frame moves in.
    if let Some(t) = truth {
        t.commit()?;
    }
    imageio::write_atomic(out, &raw)?;
    for (p, bytes) in &raw_files {
        imageio::write_atomic(p, bytes)?;
    }
    let (w, h) = (r.raw.width, r.raw.height);
    eprintln!(
        "rendered {} ({w} x {h} x {}, m = {}, {} layer(s)) -> {}",
        sc.name,
        r.raw.channels,
        sc.camera.m,
        sc.layers.len(),
        out.display()
    );
    if r.report.effects_applied.is_empty() {
        eprintln!("effects: none");
    } else {
        eprintln!("effects: {}", r.report.effects_applied.join(", "));
    }
    if let Some(dir) = &args.truth {
        eprintln!(
            "ground truth: {} image(s) in {}",
            r.truth.len(),
            dir.display()
        );
        let depth: Vec<String> = (sc.layers.iter().enumerate())
            .map(|(i, l)| format!("{i} = a' {}", l.shift))
            .collect();
        eprintln!("depth_truth.png: layer {}", depth.join(", "));
        for l in &r.report.no_truth {
            eprintln!("note: layer {l} has a fractional shift: no ground truth");
        }
    }
    Ok(())
}

/// The files a render reads: the scene file and its image textures.
fn scene_inputs(args: &Args, sc: &scene::Scene) -> Vec<PathBuf> {
    let Some(p) = &args.scene else {
        return vec![];
    };
    let base = p.parent().unwrap_or(Path::new("."));
    let mut v = vec![p.clone()];
    for l in &sc.layers {
        if let scene::texture::Texture::Image { path, .. } = &l.texture {
            v.push(base.join(path));
        }
    }
    v
}
