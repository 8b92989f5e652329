//! The generated declarations: the built-ins a stage writes as globals where wgpu has no
//! such built-in or the stage runs as compute, the emulation's own prelude and epilogue.
//! They go just before the student's first global declaration.

use super::{Rewriter, StageForm};
use crate::frontend::splice::Origin;
use crate::frontend::stage::Stage;

impl Rewriter<'_, '_> {
    /// `globals`: the private globals the in and out variables became.
    pub(super) fn prelude(&mut self, mut globals: Vec<(String, Origin)>) {
        let form = self.form;
        let generated = match form {
            StageForm::Emulated { prelude, .. } => Some(prelude.clone()),
            StageForm::Native => None,
        };
        let mut prelude: Vec<(String, Origin)> = Vec::new();
        match self.parts.stage {
            Stage::Vertex if form.is_emulated() => {
                prelude.push((
                    "vec4 _sg_gl_Position = vec4(0.0); float _sg_gl_PointSize = 1.0; int _sg_gl_Layer = 0; int _sg_gl_ViewportIndex = 0; uint _sg_vertex_index = 0u; uint _sg_instance_index = 0u; ".into(),
                    Origin::Synthetic,
                ));
                prelude.append(&mut globals);
                prelude.extend(generated.map(|g| (g, Origin::Synthetic)));
            }
            Stage::Vertex => {
                for (builtin, global) in [
                    ("gl_Layer", "int _sg_gl_Layer = 0; "),
                    ("gl_ViewportIndex", "int _sg_gl_ViewportIndex = 0; "),
                ] {
                    if self.resolved.builtins.contains(builtin) {
                        prelude.push((global.into(), Origin::Synthetic));
                    }
                }
            }
            Stage::Geometry => {
                if !form.is_emulated() {
                    prelude.push(("layout(local_size_x = 1) in; ".into(), Origin::Synthetic));
                }
                prelude.push((
                    format!(
                        "vec4 _sg_gl_in_Position[{n}]; float _sg_gl_in_PointSize[{n}]; int _sg_gl_PrimitiveIDIn = 0; int _sg_gl_InvocationID = 0; vec4 _sg_gl_Position; float _sg_gl_PointSize; int _sg_gl_Layer = 0; int _sg_gl_ViewportIndex = 0; int _sg_gl_PrimitiveID = 0; ",
                        n = self.gs_input_length()
                    ),
                    Origin::Synthetic,
                ));
                prelude.append(&mut globals);
                prelude.push((
                    generated.unwrap_or_else(|| {
                        "void _sg_EmitVertex() {} void _sg_EndPrimitive() {} ".into()
                    }),
                    Origin::Synthetic,
                ));
            }
            Stage::Fragment | Stage::Compute => {}
        }
        let text = self.parts.text;
        if !prelude.is_empty() {
            let at = self
                .parts
                .declarations
                .first_declaration
                .unwrap_or(text.len());
            self.splicer.replace_pieces(at..at, prelude);
        }
        if let StageForm::Emulated { epilogue, .. } = form {
            self.splicer
                .insert(text.len(), format!("\n{epilogue}"), Origin::Synthetic);
        }
    }
}
