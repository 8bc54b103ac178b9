//! Checks screenshots of the `kite`, `park` and `festival` examples as a
//! person would: the kite's sails, its tether and the panel are visible
//! against the sky, in the park the player and a tree too, at the festival
//! hundreds of sails, and the picture is not blank.
//! `.ci/run` renders them under xvfb with software Vulkan
//! (`kite --screenshot out/ci/kite.png --frames N`, which also writes where
//! the sails, tether and landmarks project to, `kite.points`), then runs
//! these tests with `AIRTENS_SCREENSHOT`, `AIRTENS_PARK_SCREENSHOT` and
//! `AIRTENS_FESTIVAL_SCREENSHOT` set to the PNGs.

use image::{Rgb, RgbImage};
use std::collections::HashSet;

fn distance(a: Rgb<u8>, b: Rgb<u8>) -> i32 {
    (0..3)
        .map(|i| (i32::from(a[i]) - i32::from(b[i])).abs())
        .sum()
}

/// The pixel at (x, y) among those within `r` of it that is farthest from `from`.
fn farthest_near(img: &RgbImage, x: f32, y: f32, r: i32, from: &[Rgb<u8>]) -> i32 {
    let mut best = 0;
    for dy in -r..=r {
        for dx in -r..=r {
            let (px, py) = (x as i32 + dx, y as i32 + dy);
            if px < 0 || py < 0 || px >= img.width() as i32 || py >= img.height() as i32 {
                continue;
            }
            let p = *img.get_pixel(px as u32, py as u32);
            best = best.max(from.iter().map(|&b| distance(p, b)).min().unwrap_or(0));
        }
    }
    best
}

struct Shot {
    img: RgbImage,
    rows: Vec<Vec<String>>,
    sky: Rgb<u8>,
}

fn num(s: &str) -> f32 {
    s.parse().expect("a number in the points file")
}

/// Loads the PNG named by `variable` and its points file; checks the size
/// and that the top-right corner is sky.
fn load(variable: &str) -> Shot {
    let path = std::env::var(variable).unwrap_or_else(|_| panic!("{variable} names the PNG"));
    let img = image::open(&path)
        .unwrap_or_else(|e| panic!("{path}: {e}"))
        .to_rgb8();
    let points_path = std::path::Path::new(&path).with_extension("points");
    let points = std::fs::read_to_string(&points_path)
        .unwrap_or_else(|e| panic!("{}: {e}", points_path.display()));
    let rows: Vec<Vec<String>> = points
        .lines()
        .map(|l| l.split(' ').map(String::from).collect())
        .collect();
    assert_eq!(
        rows[0],
        ["size", &img.width().to_string(), &img.height().to_string()]
    );
    // Sky: the top-right corner (the panel is on the left, the ground below).
    let sky = *img.get_pixel(img.width() - 10, 10);
    assert!(sky[2] > sky[0], "top-right corner is not sky blue: {sky:?}");
    Shot { img, rows, sky }
}

impl Shot {
    fn rows(&self, kind: &str) -> Vec<&Vec<String>> {
        self.rows.iter().filter(|r| r[0] == kind).collect()
    }

    fn on_screen(&self, x: f32, y: f32) -> bool {
        x >= 0.0 && y >= 0.0 && x < self.img.width() as f32 && y < self.img.height() as f32
    }

    /// Each sail differs from the sky.
    fn sails_visible(&self) {
        let foils = self.rows("foil");
        assert!(foils.len() >= 4, "sails on screen: {}", foils.len());
        for f in &foils {
            let (x, y) = (num(&f[1]), num(&f[2]));
            assert!(self.on_screen(x, y));
            let d = farthest_near(&self.img, x, y, 1, &[self.sky]);
            assert!(
                d > 40,
                "sail at ({x:.0}, {y:.0}) looks like sky (difference {d})"
            );
        }
    }

    /// The tether: a thin line, so it must differ from the background a few
    /// pixels to either side of it (sky or ground).
    fn tether_visible(&self) {
        let img = &self.img;
        let tethers = self.rows("tether");
        assert_eq!(tethers.len(), 1);
        let t = tethers[0];
        let (x0, y0, x1, y1) = (num(&t[1]), num(&t[2]), num(&t[3]), num(&t[4]));
        let len = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
        let (nx, ny) = (-(y1 - y0) / len, (x1 - x0) / len);
        let mut seen = 0;
        for k in 0..=4 {
            let s = k as f32 / 4.0;
            let (x, y) = (x0 + s * (x1 - x0), y0 + s * (y1 - y0));
            if x < 2.0
                || y < 2.0
                || x >= img.width() as f32 - 14.0
                || y >= img.height() as f32 - 14.0
            {
                continue;
            }
            let side = |k: f32| *img.get_pixel((x + k * nx) as u32, (y + k * ny) as u32);
            let background = [side(10.0), side(-10.0)];
            if farthest_near(img, x, y, 2, &background) > 40 {
                seen += 1;
            }
        }
        assert!(seen >= 3, "tether visible at {seen} of 5 points");
    }

    /// The panel: a dark egui window in the top-left corner.
    fn panel_visible(&self) {
        let mut dark = 0;
        let mut total = 0;
        for y in 60..400 {
            for x in 20..300 {
                let p = self.img.get_pixel(x, y);
                total += 1;
                if u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2]) < 180 {
                    dark += 1;
                }
            }
        }
        assert!(
            dark * 2 > total,
            "panel region dark in {dark} of {total} pixels"
        );
    }

    fn not_blank(&self) {
        let colours: HashSet<[u8; 3]> = self.img.pixels().map(|p| p.0).collect();
        assert!(colours.len() > 500, "only {} colours", colours.len());
    }

    /// The landmarks called `name` on screen (outside the panel's corner).
    fn landmarks(&self, name: &str) -> Vec<(f32, f32)> {
        self.rows("landmark")
            .into_iter()
            .filter(|r| r[1] == name)
            .map(|r| (num(&r[2]), num(&r[3])))
            .filter(|&(x, y)| self.on_screen(x, y) && !(x < 340.0 && y < 560.0))
            .collect()
    }
}

#[test]
#[ignore = "needs the kite example's screenshot; .ci/run renders it under xvfb and runs this"]
fn kite_example_screenshot_shows_the_kite_tether_and_panel() {
    let shot = load("AIRTENS_SCREENSHOT");
    // One kite: each rod segment, node and sail an entity of its own.
    assert_eq!(
        shot.rows("style"),
        [&vec!["style".to_string(), "Entities".into()]]
    );
    shot.sails_visible();
    shot.tether_visible();
    shot.panel_visible();
    shot.not_blank();
}

#[test]
#[ignore = "needs the park example's screenshot; .ci/run renders it under xvfb and runs this"]
fn park_example_screenshot_shows_the_player_a_tree_and_the_kite() {
    let shot = load("AIRTENS_PARK_SCREENSHOT");
    shot.sails_visible();
    shot.tether_visible();
    shot.panel_visible();
    shot.not_blank();
    // The player's orange jacket.
    let players = shot.landmarks("player");
    assert_eq!(players.len(), 1, "the player on screen");
    let (x, y) = players[0];
    let p = *shot.img.get_pixel(x as u32, y as u32);
    assert!(
        i32::from(p[0]) > i32::from(p[1]) + 40 && i32::from(p[1]) > i32::from(p[2]),
        "the player at ({x:.0}, {y:.0}) is not orange: {p:?}"
    );
    // At least one tree crown: darker green than the grass and not sky.
    let crowns = shot.landmarks("tree");
    assert!(!crowns.is_empty(), "no tree on screen");
    let green = crowns
        .iter()
        .filter(|&&(x, y)| {
            let p = *shot.img.get_pixel(x as u32, y as u32);
            p[1] > p[0] && p[1] > p[2] && distance(p, shot.sky) > 60
        })
        .count();
    assert!(
        green * 2 >= crowns.len(),
        "{green} of {} crowns on screen look like leaves",
        crowns.len()
    );
}

#[test]
#[ignore = "needs the festival example's screenshot; .ci/run renders it under xvfb and runs this"]
fn festival_example_screenshot_shows_hundreds_of_sails_and_the_panel() {
    let shot = load("AIRTENS_FESTIVAL_SCREENSHOT");
    shot.not_blank();
    // Drawn batched: two meshes for every rod and sail.
    assert_eq!(
        shot.rows("style"),
        [&vec!["style".to_string(), "Batched".into()]]
    );
    // The festival's panel: a dark window in the top-left corner.
    let dark = (20..200)
        .flat_map(|x| (40..100).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            let p = shot.img.get_pixel(x, y);
            u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2]) < 180
        })
        .count();
    assert!(dark * 2 > 180 * 60, "panel region dark in {dark} pixels");
    // The sails on screen, outside the panel, drawn by the batched mesh:
    // most of them differ from the sky around their centres.
    let sails: Vec<(f32, f32)> = shot
        .rows("foil")
        .into_iter()
        .map(|f| (num(&f[1]), num(&f[2])))
        .filter(|&(x, y)| shot.on_screen(x, y) && !(x < 420.0 && y < 200.0))
        .collect();
    assert!(sails.len() >= 400, "sails on screen: {}", sails.len());
    let seen = sails
        .iter()
        .filter(|&&(x, y)| farthest_near(&shot.img, x, y, 1, &[shot.sky]) > 40)
        .count();
    assert!(
        seen * 10 >= sails.len() * 7,
        "{seen} of {} sails on screen differ from the sky",
        sails.len()
    );
}
