//! A user's start: the built-in scenes run by name from any folder, shell
//! completions and the man page, and the README's links.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use clap::CommandFactory;
use kfvs::scenes::{PRESETS, SCENES};

/// The binary run in `dir` (an empty temporary folder: no file of the
/// repository in reach) with `args`.
fn kfvs_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kfvs"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The stems of the `.toml` files of a folder of the repository, sorted.
fn toml_stems(folder: &str) -> Vec<String> {
    let mut stems: Vec<String> = std::fs::read_dir(repo(folder))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    stems.sort();
    stems
}

#[test]
fn every_scene_and_preset_file_is_built_in_as_it_is() {
    for catalogue in [&SCENES, &PRESETS] {
        let mut names: Vec<String> = catalogue.names().map(String::from).collect();
        names.sort();
        let folder = catalogue.folder;
        assert_eq!(
            names,
            toml_stems(folder),
            "{folder}/*.toml and the built-in files of src/scenes.rs differ: list each file there"
        );
        for file in catalogue.files {
            let on_disk = std::fs::read_to_string(repo(&format!("{folder}/{}.toml", file.name)));
            assert_eq!(file.text, on_disk.unwrap(), "{folder}/{}.toml", file.name);
        }
    }
}

/// The flags that make `scene` tiny: a few cells (every region of the
/// hybrids stays on cell faces).
fn tiny_grid(scene: &str) -> Vec<&'static str> {
    let layer: kfvs::config::Layer = toml::from_str(SCENES.find("scene", scene).unwrap().text)
        .unwrap_or_else(|e| panic!("{scene}: {e}"));
    match layer.dim {
        Some(2) => vec!["--nx", "20", "--ny", "10"],
        _ => vec!["--n", "20"],
    }
}

#[test]
fn every_built_in_scene_runs_by_name_from_an_empty_folder_and_its_config_runs_again() {
    let listed = kfvs_in(Path::new("/"), &["scenes"]);
    assert!(listed.status.success(), "{}", text(&listed.stderr));
    let listed = text(&listed.stdout);
    for scene in SCENES.names() {
        let dir = tempfile::tempdir().unwrap();
        let layer: kfvs::config::Layer =
            toml::from_str(SCENES.find("", scene).unwrap().text).unwrap();
        let description = layer.description.unwrap_or_default();
        let line = listed
            .lines()
            .find(|l| l.split_whitespace().next() == Some(scene));
        let line = line.unwrap_or_else(|| panic!("kfvs scenes lists no {scene}:\n{listed}"));
        assert!(
            !description.is_empty() && line.ends_with(&description),
            "{scene}: {line:?} has not the file's description {description:?}"
        );
        let mut args = vec!["run", scene, "--t-end", "0.01", "--threads", "1"];
        args.extend(tiny_grid(scene));
        let o = kfvs_in(dir.path(), &args);
        assert!(
            o.status.success(),
            "kfvs {}: {}",
            args.join(" "),
            text(&o.stderr)
        );
        let out = dir.path().join("out").join(scene);
        let config = std::fs::read_to_string(out.join("config.toml")).unwrap();
        assert!(
            config.contains(&format!("built-in runs/{scene}.toml")),
            "{scene}: config.toml names its source:\n{config}"
        );
        let again = dir.path().join("again");
        let (config_path, again_arg) = (out.join("config.toml"), again.to_str().unwrap());
        let o = kfvs_in(
            dir.path(),
            &["run", config_path.to_str().unwrap(), "--out", again_arg],
        );
        assert!(
            o.status.success(),
            "{scene}: config.toml again: {}",
            text(&o.stderr)
        );
        let results = |folder: &Path| -> Vec<(String, Vec<u8>)> {
            let mut files: Vec<_> = std::fs::read_dir(folder)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|x| x == "csv"))
                .map(|p| {
                    (
                        p.file_name().unwrap().to_string_lossy().into(),
                        std::fs::read(&p).unwrap(),
                    )
                })
                .collect();
            files.sort();
            files
        };
        let first = results(&out);
        assert!(!first.is_empty(), "{scene}: no CSV written");
        assert!(
            first == results(&again),
            "{scene}: its config.toml gives other CSVs"
        );
    }
}

#[test]
fn an_unknown_scene_or_preset_name_is_refused_with_the_names_and_the_nearest() {
    let dir = tempfile::tempdir().unwrap();
    for (args, what, nearest, catalogue) in [
        (
            &["run", "explosin"][..],
            "scene = explosin",
            "explosion",
            &SCENES,
        ),
        (
            &["run", "seed", "--scheme", "kanel-o2"],
            "--scheme = kanel-o2",
            "kaniel-o2",
            &PRESETS,
        ),
    ] {
        let o = kfvs_in(dir.path(), args);
        let stderr = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(what), "{stderr}");
        assert!(
            stderr.contains(&format!("did you mean {nearest}?")),
            "{stderr}"
        );
        let names = catalogue.names().collect::<Vec<_>>().join(", ");
        assert!(stderr.contains(&names), "{stderr} does not list {names}");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "{args:?} wrote something"
        );
    }
}

#[test]
fn a_file_comes_before_a_built_in_name_and_a_file_may_name_a_preset() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("explosion"),
        "case = \"sod\"\nscheme = \"kaniel-o2\"\nn = 10\n",
    )
    .unwrap();
    let o = kfvs_in(dir.path(), &["run", "explosion"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let config = std::fs::read_to_string(dir.path().join("out/explosion/config.toml")).unwrap();
    for line in [
        "case = \"sod\"",
        "flux = [\"kaniel\"]",
        "order = [2]",
        "n = 10",
    ] {
        assert!(config.lines().any(|l| l == line), "{line} not in\n{config}");
    }
    assert!(
        config.contains("built-in schemes/kaniel-o2.toml < explosion <"),
        "{config}"
    );
}

/// Every subcommand's name, nested ones too (`study order` gives `order`).
fn subcommands(command: &clap::Command) -> Vec<String> {
    command
        .get_subcommands()
        .flat_map(|s| std::iter::once(s.get_name().to_string()).chain(subcommands(s)))
        .collect()
}

#[test]
fn the_bash_completion_knows_every_subcommand_and_flag() {
    let all = subcommands(&kfvs::cli::Cli::command());
    assert!(
        all.len() > 15 && all.iter().any(|s| s == "vortex"),
        "{all:?}"
    );
    let dir = tempfile::tempdir().unwrap();
    let o = kfvs_in(dir.path(), &["completions", "bash"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let script = text(&o.stdout);
    let words: Vec<&str> = script
        .split(|c: char| c.is_whitespace() || c == '"')
        .collect();
    for name in all
        .iter()
        .map(String::as_str)
        .chain(["--flux", "--t-end", "--scheme"])
    {
        assert!(words.contains(&name), "the bash completion lacks {name}");
    }
    for shell in ["zsh", "fish", "elvish", "powershell"] {
        let o = kfvs_in(dir.path(), &["completions", shell]);
        assert!(
            o.status.success() && text(&o.stdout).contains("flux"),
            "{shell}"
        );
    }
    assert_eq!(
        kfvs_in(dir.path(), &["completions", "tcsh"]).status.code(),
        Some(2)
    );
}

#[test]
fn the_man_page_is_roff_with_every_subcommand() {
    let dir = tempfile::tempdir().unwrap();
    let o = kfvs_in(dir.path(), &["man"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let roff = text(&o.stdout);
    // Requests of the man macros (and roff's own) a page may use.
    let known = [
        "TH", "SH", "SS", "TP", "PP", "LP", "IP", "B", "I", "BR", "IR", "RS", "RE", "br", "sp",
        "ie", "el", "nh", "ad", "fi", "nf", "in", "ti", "ds",
    ];
    let mut sections = Vec::new();
    let mut items: Vec<(String, String)> = Vec::new();
    let mut lines = roff.lines();
    while let Some(line) = lines.next() {
        let Some(request) = line.strip_prefix('.').or_else(|| line.strip_prefix('\'')) else {
            continue;
        };
        let name = request.split_whitespace().next().unwrap_or("");
        assert!(
            name.starts_with('\\') || known.contains(&name),
            "unknown request {line:?}"
        );
        match name {
            "TH" => assert!(
                sections.is_empty() && request.starts_with("TH kfvs 1 "),
                "{line}"
            ),
            "SH" => sections.push(request[2..].trim().trim_matches('"').to_string()),
            "TP" => items.push((
                sections.last().cloned().unwrap_or_default(),
                lines.next().unwrap().into(),
            )),
            _ => {}
        }
    }
    assert!(roff.contains("\n.TH kfvs 1 "), "no title");
    // Where groff is installed, it reads the page without a warning.
    let mut groff = Command::new("groff");
    groff
        .args(["-man", "-ww", "-z"])
        .stdin(std::process::Stdio::piped());
    if let Ok(mut child) = groff.stderr(std::process::Stdio::piped()).spawn() {
        use std::io::Write;
        child
            .stdin
            .take()
            .unwrap()
            .write_all(roff.as_bytes())
            .unwrap();
        let checked = child.wait_with_output().unwrap();
        assert!(
            checked.status.success() && checked.stderr.is_empty(),
            "groff: {}",
            text(&checked.stderr)
        );
    }
    for section in ["NAME", "SYNOPSIS", "DESCRIPTION", "OPTIONS", "SUBCOMMANDS"] {
        assert!(
            sections.iter().any(|s| s == section),
            "no section {section}: {sections:?}"
        );
    }
    let top = kfvs::cli::Cli::command();
    for sub in top.get_subcommands().map(|s| s.get_name()) {
        let item = format!("kfvs\\-{}(1)", sub.replace('-', "\\-"));
        assert!(
            items
                .iter()
                .any(|(section, text)| section == "SUBCOMMANDS" && text.contains(&item)),
            "SUBCOMMANDS has no item {item}: {items:?}"
        );
    }
    let pages = dir.path().join("man1");
    let o = kfvs_in(dir.path(), &["man", "--dir", "man1"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for sub in top.get_subcommands().map(|s| s.get_name()) {
        let page = std::fs::read_to_string(pages.join(format!("kfvs-{sub}.1"))).unwrap();
        assert!(
            page.contains(&format!("\n.TH kfvs-{sub} 1 ")),
            "{sub}: {}",
            &page[..40]
        );
    }
}

#[test]
fn every_relative_link_of_the_readme_is_a_file_of_the_repository() {
    let readme = std::fs::read_to_string(repo("README.md")).unwrap();
    let root = repo("").canonicalize().unwrap();
    let mut links = 0;
    for (at, _) in readme.match_indices("](") {
        let target = &readme[at + 2..];
        let target = &target[..target.find(')').expect("a link ends with )")];
        let path = target.split('#').next().unwrap();
        if path.is_empty() || target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        links += 1;
        let file = root.join(path).canonicalize();
        let file = file.unwrap_or_else(|e| panic!("README.md links {target}: {e}"));
        assert!(
            file.starts_with(&root),
            "README.md links {target}, outside the repository"
        );
    }
    assert!(links >= 5, "README.md has {links} relative links");
}
