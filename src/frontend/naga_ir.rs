//! naga's GLSL front end, and a repair of IR it makes that its other back ends cannot
//! write: an `out` or `inout` argument that is part of a variable (`f(a[1])`, `f(s.v)`) is
//! passed as a pointer into the variable, which the SPIR-V writer (Vulkan) does not accept
//! (it stops in `unreachable!`: "Expression is not cached"), where GLSL's own rule is a
//! copy in and out. The repair passes a temporary instead, copied from the part before the
//! call and back into it after, as GLSL 4.50 section 6.1.1 describes the call.

use naga::{Block, Expression, Function, Handle, LocalVariable, Range, Span, Statement, Type};

/// Parses `text` with naga's GLSL front end and repairs what it made (see above).
pub fn parse(
    options: &naga::front::glsl::Options,
    text: &str,
) -> Result<naga::Module, naga::front::glsl::ParseErrors> {
    let mut module = naga::front::glsl::Frontend::default().parse(options, text)?;
    copy_pointer_arguments(&mut module);
    Ok(module)
}

/// Passes each pointer argument into part of a variable through a temporary.
pub fn copy_pointer_arguments(module: &mut naga::Module) {
    let signatures: Vec<Vec<Option<Handle<Type>>>> = module
        .functions
        .iter()
        .map(|(_, f)| {
            f.arguments
                .iter()
                .map(|a| match module.types[a.ty].inner {
                    naga::TypeInner::Pointer { base, .. } => Some(base),
                    _ => None,
                })
                .collect()
        })
        .collect();
    for (_, function) in module.functions.iter_mut() {
        repair(function, &signatures);
    }
    for entry in module.entry_points.iter_mut() {
        repair(&mut entry.function, &signatures);
    }
}

fn repair(function: &mut Function, signatures: &[Vec<Option<Handle<Type>>>]) {
    let body = std::mem::take(&mut function.body);
    function.body = repaired(body, function, signatures);
}

fn repaired(
    block: Block,
    function: &mut Function,
    signatures: &[Vec<Option<Handle<Type>>>],
) -> Block {
    let mut out = Block::with_capacity(block.len());
    for (statement, span) in block.span_into_iter() {
        let mut nested = |b: Block| repaired(b, function, signatures);
        let statement = match statement {
            Statement::Block(b) => Statement::Block(nested(b)),
            Statement::If {
                condition,
                accept,
                reject,
            } => {
                let accept = nested(accept);
                let reject = nested(reject);
                Statement::If {
                    condition,
                    accept,
                    reject,
                }
            }
            Statement::Switch { selector, cases } => Statement::Switch {
                selector,
                cases: cases
                    .into_iter()
                    .map(|case| naga::SwitchCase {
                        body: nested(case.body),
                        ..case
                    })
                    .collect(),
            },
            Statement::Loop {
                body,
                continuing,
                break_if,
            } => {
                let body = nested(body);
                let continuing = nested(continuing);
                Statement::Loop {
                    body,
                    continuing,
                    break_if,
                }
            }
            Statement::Call {
                function: callee,
                arguments,
                result,
            } => {
                let parameters = signatures.get(callee.index()).cloned().unwrap_or_default();
                call(
                    (&mut out, span, function),
                    (callee, arguments, result),
                    &parameters,
                );
                continue;
            }
            other => other,
        };
        out.push(statement, span);
    }
    out
}

/// One call, its pointers into parts of variables passed through temporaries.
fn call(
    (out, span, function): (&mut Block, Span, &mut Function),
    (callee, mut arguments, result): (
        Handle<Function>,
        Vec<Handle<Expression>>,
        Option<Handle<Expression>>,
    ),
    parameters: &[Option<Handle<Type>>],
) {
    let mut copied_back = Vec::new();
    for (argument, parameter) in arguments.iter_mut().zip(parameters) {
        let Some(ty) = parameter else { continue };
        let part = matches!(
            function.expressions[*argument],
            Expression::Access { .. } | Expression::AccessIndex { .. }
        );
        if !part {
            continue;
        }
        let temporary = function.local_variables.append(
            LocalVariable {
                name: None,
                ty: *ty,
                init: None,
            },
            span,
        );
        let pointer = function
            .expressions
            .append(Expression::LocalVariable(temporary), span);
        let before = emitted_load(out, span, function, *argument);
        out.push(
            Statement::Store {
                pointer,
                value: before,
            },
            span,
        );
        copied_back.push((*argument, pointer));
        *argument = pointer;
    }
    out.push(
        Statement::Call {
            function: callee,
            arguments,
            result,
        },
        span,
    );
    for (part, temporary) in copied_back {
        let after = emitted_load(out, span, function, temporary);
        out.push(
            Statement::Store {
                pointer: part,
                value: after,
            },
            span,
        );
    }
}

fn emitted_load(
    out: &mut Block,
    span: Span,
    function: &mut Function,
    pointer: Handle<Expression>,
) -> Handle<Expression> {
    let load = function
        .expressions
        .append(Expression::Load { pointer }, span);
    out.push(Statement::Emit(Range::new_from_bounds(load, load)), span);
    load
}

#[cfg(test)]
mod tests {
    /// The SPIR-V writer's verdict on `body` after a compute shader's head, repaired.
    fn spirv(body: &str) -> Result<(), String> {
        let text = format!("#version 450\nlayout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B {{ vec4 o[]; }};\n{body}");
        let options = naga::front::glsl::Options::from(naga::ShaderStage::Compute);
        let module = super::parse(&options, &text).map_err(|e| e.emit_to_string(&text))?;
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .map_err(|e| e.emit_to_string(&text))?;
        let written = std::panic::catch_unwind(|| {
            naga::back::spv::write_vec(&module, &info, &Default::default(), None)
        });
        match written {
            Ok(Ok(_)) => Ok(()),
            Ok(Err(e)) => Err(e.to_string()),
            Err(_) => Err("the SPIR-V writer panicked".into()),
        }
    }

    #[test]
    fn parts_of_variables_as_out_arguments_are_written() {
        let f = "void f(int i, out vec4 c) { c = vec4(i); o[i] = c; }\n";
        let g = "void g(int i, inout vec4 c) { c += vec4(i); o[i] = c; }\n";
        for main in [
            "void main() { vec4 a[3]; f(0, a[1]); o[2] = a[1]; }",
            "void main() { vec4 a[3]; for (int k = 0; k < 2; k++) { f(k, a[k]); } }",
            "struct S { vec4 v; };\nvoid main() { S s; f(0, s.v); o[1] = s.v; }",
            "void main() { vec4 a[3]; a[0] = vec4(1.0); int j = int(o[0].x); if (j > 0) { g(0, a[j]); } }",
            "void main() { vec4 a; f(0, a); o[1] = a; }",
        ] {
            let body = if main.contains("g(") {
                format!("{g}{main}\n")
            } else {
                format!("{f}{main}\n")
            };
            assert_eq!(spirv(&body), Ok(()), "{main}");
        }
    }
}
