//! `auv scenarios` and `auv scenarios show NAME`.

use auv_core::scenario::{BUILTIN, Scenario};

use crate::args::{ScenariosAction, ScenariosArgs};
use crate::error::CliError;
use crate::exit::ExitStatus;
use crate::printer::Printer;

/// Lists the built-in scenarios, or prints one's TOML.
pub fn scenarios(args: &ScenariosArgs) -> Result<ExitStatus, CliError> {
    let printer = Printer::new(false);
    match &args.action {
        None => {
            let width = BUILTIN.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
            let mut out = String::new();
            for (name, _) in BUILTIN {
                let description = Scenario::builtin(name)
                    .map(|s| s.spec().description.clone())
                    .unwrap_or_else(|e| format!("(invalid: {e})"));
                out.push_str(&format!("{name:width$}  {description}\n"));
            }
            printer.out(&out);
        }
        Some(ScenariosAction::Show(show)) => {
            let scenario = Scenario::builtin(&show.name).map_err(|e| CliError::new(e.message))?;
            let text = BUILTIN
                .iter()
                .find(|(n, _)| *n == scenario.name())
                .map_or_else(|| scenario.to_toml(), |(_, t)| (*t).to_owned());
            printer.out(&text);
        }
    }
    Ok(ExitStatus::Success)
}
