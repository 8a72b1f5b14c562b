//! The `ControllerKind` of a law family whose builder takes an optional `[safety]`: the name,
//! the plain and the filtered build, and the family's own items.

/// `impl ControllerKind for $config` named `$name`, built by `$build(self, ctx, settings)`,
/// with the family's further items `$extra`.
macro_rules! law_kind {
    ($config:ty, $name:literal, $build:path, { $($extra:tt)* }) => {
        impl $crate::kinds::ControllerKind for $config {
            fn name(&self) -> &str {
                $name
            }

            fn build(
                &self,
                ctx: &$crate::kinds::AgentContext<'_>,
            ) -> Result<Box<dyn $crate::agent::AgentController>, $crate::ConfigError> {
                $build(self, ctx, None)
            }

            fn build_filtered(
                &self,
                ctx: &$crate::kinds::AgentContext<'_>,
                settings: $crate::safety::safety_config::ResolvedSafety,
            ) -> Result<Box<dyn $crate::agent::AgentController>, $crate::ConfigError> {
                $build(self, ctx, Some(settings))
            }

            $($extra)*
        }
    };
}
pub(crate) use law_kind;
