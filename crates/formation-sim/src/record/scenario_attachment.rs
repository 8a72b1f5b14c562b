//! The scenario a log was recorded from, as an MCAP attachment `scenario.toml` (the validated
//! scenario with the run's overrides applied): a report draws the paper figures of the run
//! itself, even where the scenario file has changed or moved. Foxglove lists it under the
//! log's attachments.

/// Name of the attachment.
pub const SCENARIO_ATTACHMENT: &str = "scenario.toml";

/// Its media type.
pub const SCENARIO_MEDIA_TYPE: &str = "application/toml";

/// The text of the `scenario.toml` attachment of an MCAP file, read from its first records
/// (the recorder writes it before the first chunk, so a log cut short still has it).
pub fn scenario_attachment(bytes: &[u8]) -> Option<String> {
    let records = mcap::read::LinearReader::new_with_options(bytes, mcap::read::Options::IgnoreEndMagic.into()).ok()?;
    for record in records {
        match record.ok()? {
            mcap::records::Record::Attachment { header, data, .. } if header.name == SCENARIO_ATTACHMENT => {
                return String::from_utf8(data.into_owned()).ok();
            }
            mcap::records::Record::Chunk { .. } | mcap::records::Record::Message { .. } => return None,
            _ => {}
        }
    }
    None
}
