//! TORCS track XML (loader versions 3 and 4) → [`TrackData`].
//!
//! Reads exactly the attributes TORCS's `track3.cpp` / `track4.cpp` read,
//! keeps "absent" as `None`, converts units, and resolves the surfaces the
//! track uses (track-defined first, then TORCS's shared table).

use std::collections::BTreeMap;

use super::data::{FORMAT, GridData, MainData, SegmentData, SegmentKind, SideData, TrackData};
use super::error::TrackError;
use super::materials::{self, MaterialDef};
use super::params::{self, Section, Value};

/// Import a TORCS track file's text. `name` is the internal track name
/// (usually the file stem) and `file` names the source in errors.
pub fn import_torcs(xml: &str, name: &str, file: &str) -> Result<TrackData, TrackError> {
    let top = params::parse(xml, file)?;
    let ctx = Ctx { file };
    let header = top.get("Header");
    let hstr = |k: &str| header.and_then(|h| h.str(k)).unwrap_or("").to_string();
    let version = match header {
        Some(h) => ctx.num(h, "Header", "version")?.unwrap_or(0.0),
        None => 0.0,
    };
    let version = if version >= 4.0 { 4 } else { 3 };

    let main_sec = top
        .get("Main Track")
        .ok_or_else(|| TrackError::MissingSection {
            file: file.to_string(),
            section: "Main Track".into(),
        })?;
    let mpath = "Main Track";
    let mut main = MainData {
        width: ctx.num(main_sec, mpath, "width")?.unwrap_or(15.0),
        surface: main_sec.str("surface").unwrap_or("asphalt").to_string(),
        profil_steps_length: ctx.num(main_sec, mpath, "profil steps length")?,
        right: SideData::default(),
        left: SideData::default(),
    };
    let list_name = if version >= 4 {
        "Track Segments"
    } else {
        "segments"
    };
    let list = main_sec
        .get(list_name)
        .ok_or_else(|| TrackError::MissingSection {
            file: file.to_string(),
            section: format!("Main Track/{list_name}"),
        })?;
    if version >= 4 {
        main.right = ctx.side_v4(main_sec, mpath, "Right", true)?;
        main.left = ctx.side_v4(main_sec, mpath, "Left", true)?;
    } else {
        main.right = ctx.side_v3(main_sec, mpath, 'r', true)?;
        main.left = ctx.side_v3(main_sec, mpath, 'l', true)?;
    }

    let mut segments = Vec::new();
    for sec in &list.sections {
        let spath = format!("Main Track/{list_name}/{}", sec.name);
        if let Some(seg) = ctx.segment(sec, &spath, version)? {
            segments.push(seg);
        }
    }
    if segments.is_empty() {
        return Err(TrackError::Empty(name.to_string()));
    }

    let grid = match top.get("Starting Grid") {
        Some(g) => {
            let p = "Starting Grid";
            GridData {
                rows: ctx.num(g, p, "rows")?.map(|r| r.max(1.0) as u32),
                distance_to_start: ctx.num(g, p, "distance to start")?,
                distance_between_columns: ctx.num(g, p, "distance between columns")?,
                offset_within_column: ctx.num(g, p, "offset within a column")?,
                pole_position_side: g.str("pole position side").map(str::to_string),
                initial_height: ctx.num(g, p, "initial height")?,
            }
        }
        None => GridData::default(),
    };

    let defined = ctx.track_surfaces(top.get("Surfaces"))?;
    let mut surfaces = BTreeMap::new();
    for used in used_surfaces(&main, &segments) {
        let def = defined
            .get(&used)
            .copied()
            .or_else(|| materials::shared(&used))
            .unwrap_or_default();
        surfaces.insert(used, def.resolve(version));
    }

    Ok(TrackData {
        format: FORMAT.to_string(),
        name: name.to_string(),
        title: hstr("name"),
        category: hstr("category"),
        torcs_version: version,
        author: hstr("author"),
        copyright: copyright_line(xml),
        source: String::new(),
        license: "GPL-2.0-or-later".to_string(),
        main,
        grid,
        surfaces,
        segments,
    })
}

/// The "copyright : (C) ..." line of a TORCS file's header comment.
fn copyright_line(xml: &str) -> String {
    xml.lines()
        .take(40)
        .find_map(|l| {
            let t = l.trim();
            let lower = t.to_ascii_lowercase();
            lower
                .starts_with("copyright")
                .then(|| t.split_once(':').map_or(t, |(_, v)| v).trim().to_string())
        })
        .unwrap_or_default()
}

/// Every surface name a track can reach, including the TORCS fall-backs.
fn used_surfaces(main: &MainData, segments: &[SegmentData]) -> Vec<String> {
    let mut names = vec![main.surface.clone(), "grass".into(), "barrier".into()];
    let mut side = |s: &SideData| {
        for n in [&s.side_surface, &s.border_surface, &s.barrier_surface]
            .into_iter()
            .flatten()
        {
            names.push(n.clone());
        }
    };
    side(&main.right);
    side(&main.left);
    for seg in segments {
        side(&seg.right);
        side(&seg.left);
    }
    names.extend(segments.iter().filter_map(|s| s.surface.clone()));
    names.sort();
    names.dedup();
    names
}

struct Ctx<'a> {
    file: &'a str,
}

impl Ctx<'_> {
    fn bad(&self, section: &str, attribute: &str, message: String) -> TrackError {
        TrackError::BadAttribute {
            file: self.file.to_string(),
            section: section.to_string(),
            attribute: attribute.to_string(),
            message,
        }
    }

    /// A numeric attribute; present-but-text is an error, absent is `None`.
    fn num(&self, sec: &Section, path: &str, name: &str) -> Result<Option<f64>, TrackError> {
        match sec.value(name) {
            None => Ok(None),
            Some(Value::Num(v)) if v.is_finite() => Ok(Some(*v)),
            Some(Value::Num(v)) => Err(self.bad(path, name, format!("value {v} is not finite"))),
            Some(Value::Str(s)) => Err(self.bad(
                path,
                name,
                format!("expected a number (attnum), found text {s:?}"),
            )),
        }
    }

    fn deg(&self, sec: &Section, path: &str, name: &str) -> Result<Option<f64>, TrackError> {
        Ok(self.num(sec, path, name)?.map(|rad| tidy(rad.to_degrees())))
    }

    fn text(sec: &Section, name: &str) -> Option<String> {
        sec.str(name).map(str::to_string)
    }

    /// v4: `<Right|Left> Side/Border/Barrier` sub-sections of `sec`.
    fn side_v4(
        &self,
        sec: &Section,
        path: &str,
        which: &str,
        main_level: bool,
    ) -> Result<SideData, TrackError> {
        let mut d = SideData::default();
        let name = format!("{which} Side");
        if let Some(s) = sec.get(&name) {
            let p = format!("{path}/{name}");
            d.side_width = self.num(s, &p, "width")?;
            d.side_surface = Self::text(s, "surface");
            if main_level {
                d.side_banking = Self::text(s, "banking type");
            } else {
                d.side_start_width = self.num(s, &p, "start width")?;
                d.side_end_width = self.num(s, &p, "end width")?;
            }
        }
        let name = format!("{which} Border");
        if let Some(s) = sec.get(&name) {
            let p = format!("{path}/{name}");
            d.border_width = self.num(s, &p, "width")?;
            d.border_height = self.num(s, &p, "height")?;
            d.border_style = Self::text(s, "style");
            d.border_surface = Self::text(s, "surface");
        }
        let name = format!("{which} Barrier");
        if let Some(s) = sec.get(&name) {
            let p = format!("{path}/{name}");
            d.barrier_width = self.num(s, &p, "width")?;
            d.barrier_height = self.num(s, &p, "height")?;
            d.barrier_style = Self::text(s, "style");
            d.barrier_surface = Self::text(s, "surface");
        }
        Ok(d)
    }

    /// v3: `rside width`, `lborder surface`, ... attributes of `sec` itself.
    /// Barriers are only read at Main Track level (as TORCS does).
    fn side_v3(
        &self,
        sec: &Section,
        path: &str,
        c: char,
        main_level: bool,
    ) -> Result<SideData, TrackError> {
        let k = |what: &str| format!("{c}{what}");
        let mut d = SideData {
            side_surface: Self::text(sec, &k("side surface")),
            border_width: self.num(sec, path, &k("border width"))?,
            border_height: self.num(sec, path, &k("border height"))?,
            border_style: Self::text(sec, &k("border style")),
            border_surface: Self::text(sec, &k("border surface")),
            ..SideData::default()
        };
        if main_level {
            d.side_width = self.num(sec, path, &k("side width"))?;
            d.side_banking = Self::text(sec, &k("side type"));
            d.barrier_width = self.num(sec, path, &k("barrier width"))?;
            d.barrier_height = self.num(sec, path, &k("barrier height"))?;
            d.barrier_style = Self::text(sec, &k("barrier style"));
            d.barrier_surface = Self::text(sec, &k("barrier surface"));
        } else {
            d.side_start_width = self.num(sec, path, &k("side start width"))?;
            d.side_end_width = self.num(sec, path, &k("side end width"))?;
        }
        Ok(d)
    }

    fn segment(
        &self,
        sec: &Section,
        path: &str,
        version: u32,
    ) -> Result<Option<SegmentData>, TrackError> {
        let kind = match sec.value("type") {
            None => return Ok(None), // TORCS skips entries without a type
            Some(Value::Str(t)) => match t.as_str() {
                "str" => SegmentKind::Str,
                "lft" => SegmentKind::Lft,
                "rgt" => SegmentKind::Rgt,
                other => {
                    return Err(self.bad(
                        path,
                        "type",
                        format!("expected \"str\", \"lft\" or \"rgt\", found {other:?}"),
                    ));
                }
            },
            Some(Value::Num(v)) => {
                return Err(self.bad(path, "type", format!("expected text, found number {v}")));
            }
        };
        let n = |name: &str| self.num(sec, path, name);
        let mut s = SegmentData::new(sec.name.clone(), kind);
        match kind {
            SegmentKind::Str => {
                s.lg = n("lg")?;
                if s.lg.is_none() {
                    return Err(self.bad(path, "lg", "a straight needs a length".into()));
                }
            }
            SegmentKind::Lft | SegmentKind::Rgt => {
                s.radius = n("radius")?;
                s.end_radius = n("end radius")?;
                s.arc_deg = self.deg(sec, path, "arc")?;
                if s.radius.is_none() {
                    return Err(self.bad(path, "radius", "a turn needs a radius".into()));
                }
                if s.arc_deg.is_none() {
                    return Err(self.bad(path, "arc", "a turn needs an arc".into()));
                }
            }
        }
        s.surface = Self::text(sec, "surface");
        s.profil = Self::text(sec, "profil");
        s.profil_steps = n("profil steps")?;
        s.profil_steps_length = n("profil steps length")?;
        s.z_start = n("z start")?;
        s.z_end = n("z end")?;
        s.z_start_left = n("z start left")?;
        s.z_start_right = n("z start right")?;
        s.z_end_left = n("z end left")?;
        s.z_end_right = n("z end right")?;
        s.grade = n("grade")?;
        s.banking_start_deg = self.deg(sec, path, "banking start")?;
        s.banking_end_deg = self.deg(sec, path, "banking end")?;
        s.profil_start_tangent = n("profil start tangent")?;
        s.profil_end_tangent = n("profil end tangent")?;
        s.profil_start_tangent_left = n("profil start tangent left")?;
        s.profil_start_tangent_right = n("profil start tangent right")?;
        s.profil_end_tangent_left = n("profil end tangent left")?;
        s.profil_end_tangent_right = n("profil end tangent right")?;
        if version >= 4 {
            s.right = self.side_v4(sec, path, "Right", false)?;
            s.left = self.side_v4(sec, path, "Left", false)?;
        } else {
            s.right = self.side_v3(sec, path, 'r', false)?;
            s.left = self.side_v3(sec, path, 'l', false)?;
        }
        for v in [
            &mut s.lg,
            &mut s.radius,
            &mut s.end_radius,
            &mut s.grade,
            &mut s.profil_start_tangent,
            &mut s.profil_end_tangent,
            &mut s.profil_start_tangent_left,
            &mut s.profil_start_tangent_right,
            &mut s.profil_end_tangent_left,
            &mut s.profil_end_tangent_right,
        ]
        .into_iter()
        .flatten()
        {
            *v = tidy(*v);
        }
        Ok(Some(s))
    }

    /// Surfaces the track file defines itself (any section under `Surfaces`).
    fn track_surfaces(
        &self,
        sec: Option<&Section>,
    ) -> Result<BTreeMap<String, MaterialDef>, TrackError> {
        let mut out = BTreeMap::new();
        let Some(sec) = sec else { return Ok(out) };
        let mut stack: Vec<(&Section, String)> = vec![(sec, "Surfaces".to_string())];
        while let Some((s, path)) = stack.pop() {
            for sub in &s.sections {
                let p = format!("{path}/{}", sub.name);
                if !sub.attrs.is_empty() {
                    let n = |k: &str| self.num(sub, &p, k);
                    out.insert(
                        sub.name.clone(),
                        MaterialDef {
                            friction: n("friction")?,
                            rolling_resistance: n("rolling resistance")?,
                            roughness: n("roughness")?,
                            roughness_wavelength: n("roughness wavelength")?,
                            damage: n("dammage")?,
                            rebound: n("rebound")?,
                        },
                    );
                }
                stack.push((sub, p));
            }
        }
        Ok(out)
    }
}

/// Round to 12 significant digits so unit conversions print cleanly (3 % → 0.03).
fn tidy(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}
