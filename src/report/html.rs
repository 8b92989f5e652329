//! The HTML report, from a minijinja template teachers can restyle
//! (`grader/templates/report.html`).

use crate::grading::TaskResult;

pub fn render(
    template: &str,
    result: &TaskResult,
    crosses: &[(String, Vec<(String, String)>)],
    live: Option<u64>,
) -> Result<String, minijinja::Error> {
    let mut environment = minijinja::Environment::new();
    environment.add_template("report.html", template)?;
    environment
        .get_template("report.html")?
        .render(minijinja::context! {
            result => minijinja::Value::from(minijinja::value::Serde(result)),
            crosses => minijinja::Value::from(minijinja::value::Serde(crosses)),
            live => live,
            hints => super::distinct_hints(result).into_iter().map(str::to_owned).collect::<Vec<_>>(),
        })
}
