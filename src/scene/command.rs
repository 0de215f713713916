//! Inline commands (a scene line starting with `!`, read by Radiance's
//! readobj.c through `popen`). `xform` and `genbox` run in-process, also as
//! stages of a pipeline such as `!genbox m b 1 1 1 | xform -rz 30`; any
//! other command runs through `sh -c` in the directory of the file that
//! holds it, and its output is read as scene text.

use super::parser::{CommandPolicy, RawPrim, Reader, MAX_DEPTH};
use super::{genbox, xform};
use super::{SceneError, SceneErrorKind as K, Span};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::Arc;

/// Run the inline command `cmd` (the text after `!`) found at `span` in a
/// file whose directory is `dir`, and return the primitives it makes.
pub fn run(
    reader: &mut Reader,
    cmd: &str,
    span: &Span,
    dir: &Path,
    depth: usize,
) -> Result<Vec<RawPrim>, SceneError> {
    if reader.policy == CommandPolicy::Refuse {
        return Err(SceneError::new(
            span.clone(),
            K::CommandRefused {
                command: cmd.to_string(),
            },
        ));
    }
    if depth >= MAX_DEPTH {
        return Err(SceneError::new(
            span.clone(),
            K::TooDeep { limit: MAX_DEPTH },
        ));
    }
    let Some(stages) = pipeline(cmd) else {
        return shell(reader, cmd, cmd, span, dir, depth);
    };
    let mut prims: Option<Vec<RawPrim>> = None;
    for (i, stage) in stages.iter().enumerate() {
        let (program, args) = (stage.words[0].as_str(), &stage.words[1..]);
        let out = match program {
            "xform" => {
                let mut ctx = xform::Ctx {
                    reader,
                    span,
                    dir,
                    depth,
                };
                xform::run(&mut ctx, args, prims.as_deref())?
            }
            "genbox" if i == 0 => genbox::run(args, span)?,
            _ if i == 0 => shell(reader, cmd, &stage.text, span, dir, depth)?,
            _ => unreachable!("pipeline() only plans xform after the first stage"),
        };
        prims = Some(out);
    }
    Ok(prims.unwrap_or_default())
}

/// One stage of a pipeline: its text and its words.
struct Stage {
    text: String,
    words: Vec<String>,
}

/// Split `cmd` into pipeline stages if it can run in-process: no shell
/// syntax but `|` and quotes, and every stage after the first an `xform`.
fn pipeline(cmd: &str) -> Option<Vec<Stage>> {
    let mut stages = Vec::new();
    let mut words: Vec<String> = Vec::new();
    let mut text = String::new();
    let mut word: Option<String> = None;
    let mut quote: Option<char> = None;
    for c in cmd.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), '$' | '`' | '\\') => return None,
            (Some(_), c) => word.get_or_insert_with(String::new).push(c),
            (None, '"' | '\'') => {
                quote = Some(c);
                word.get_or_insert_with(String::new);
            }
            (None, '|') => {
                words.extend(word.take());
                stages.push(Stage {
                    text: std::mem::take(&mut text).trim().to_string(),
                    words: std::mem::take(&mut words),
                });
                continue;
            }
            (None, c) if c.is_whitespace() => words.extend(word.take()),
            (None, c) if ";&<>$`\\*?~(){}[]#=".contains(c) => return None,
            (None, c) => word.get_or_insert_with(String::new).push(c),
        }
        text.push(c);
    }
    if quote.is_some() {
        return None;
    }
    words.extend(word.take());
    stages.push(Stage {
        text: text.trim().to_string(),
        words,
    });
    let in_process = |s: &Stage, i: usize| match s.words.first().map(String::as_str) {
        Some("xform") => true,
        Some(_) => i == 0,
        None => false,
    };
    let all_ok = stages.iter().enumerate().all(|(i, s)| in_process(s, i));
    let any_builtin = stages.iter().any(|s| {
        matches!(
            s.words.first().map(String::as_str),
            Some("xform" | "genbox")
        )
    });
    (all_ok && any_builtin).then_some(stages)
}

/// Run `stage` through `sh -c` in `dir` and read its output as scene text
/// named `!cmd` in spans.
fn shell(
    reader: &mut Reader,
    cmd: &str,
    stage: &str,
    span: &Span,
    dir: &Path,
    depth: usize,
) -> Result<Vec<RawPrim>, SceneError> {
    if reader.policy != CommandPolicy::All {
        return Err(SceneError::new(
            span.clone(),
            K::CommandRefused {
                command: cmd.to_string(),
            },
        ));
    }
    let cwd = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let failed = |status: String, stderr: String| {
        SceneError::new(
            span.clone(),
            K::CommandFailed {
                command: cmd.to_string(),
                status,
                stderr,
            },
        )
    };
    let out = Command::new("sh")
        .arg("-c")
        .arg(stage)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| failed("an error starting sh".to_string(), e.to_string()))?;
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    match out.status.code() {
        Some(0) => {
            if let Some(line) = stderr.lines().map(str::trim).find(|l| !l.is_empty()) {
                reader.warnings.push(format!("{span}: !{cmd}: {line}"));
            }
        }
        Some(127) => {
            let program = stage.split_whitespace().next().unwrap_or("").to_string();
            return Err(SceneError::new(
                span.clone(),
                K::MissingProgram {
                    program,
                    command: cmd.to_string(),
                },
            ));
        }
        Some(code) => return Err(failed(format!("exit status {code}"), stderr)),
        None => return Err(failed("a signal".to_string(), stderr)),
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let name: Arc<str> = Arc::from(format!("!{cmd}"));
    let mut prims = Vec::new();
    reader.read_text(&text, name, dir, depth + 1, &mut |p| {
        prims.push(p);
        Ok(())
    })?;
    Ok(prims)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(cmd: &str) -> Option<Vec<Vec<String>>> {
        pipeline(cmd).map(|st| st.into_iter().map(|s| s.words).collect())
    }

    #[test]
    fn pipelines_of_builtins_run_in_process() {
        let p = plan("genbox m 'b x' 1 1 1 | xform -rz 30").unwrap();
        assert_eq!(p[0], ["genbox", "m", "b x", "1", "1", "1"]);
        assert_eq!(p[1], ["xform", "-rz", "30"]);
        let p = plan("gensky 3 21 12 | xform -rz 10").unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(
            pipeline("gensky 3 21 12 | xform -rz 10").unwrap()[0].text,
            "gensky 3 21 12"
        );
    }

    #[test]
    fn shell_syntax_goes_to_the_shell() {
        assert!(plan("gensky 3 21 12").is_none());
        assert!(plan("genbox m b 1 1 1 | sed s/m/n/").is_none());
        assert!(plan("xform -t 1 0 0 *.rad").is_none());
        assert!(plan("xform a.rad > out").is_none());
        assert!(plan("xform a.rad |").is_none());
    }
}
