//! RustDDS readers and writers of payload bytes as they are: the request/reply convention is
//! only known once a request has been looked at, so (de)serialization happens above DDS.

use ros2_client::dds::rustdds::bytes::Bytes;
use ros2_client::dds::rustdds::no_key::{Decode, DeserializerAdapter, SerializerAdapter};
use ros2_client::dds::rustdds::RepresentationIdentifier;

/// One sample's serialized payload (after the encapsulation header) and its encoding.
#[derive(Clone, Debug)]
pub struct RawSample {
    pub bytes: Bytes,
    pub encoding: RepresentationIdentifier,
}

/// Passes samples through; ROS 2 speaks plain CDR (XCDR1), little or big endian.
pub struct RawAdapter;

#[derive(Debug, thiserror::Error)]
#[error("never fails")]
pub struct Infallible;

impl DeserializerAdapter<RawSample> for RawAdapter {
    type Error = Infallible;
    type Decoded = RawSample;

    fn supported_encodings() -> &'static [RepresentationIdentifier] {
        &[
            RepresentationIdentifier::CDR_LE,
            RepresentationIdentifier::CDR_BE,
        ]
    }

    fn transform_decoded(decoded: RawSample) -> RawSample {
        decoded
    }
}

/// The decoder `SimpleDataReader::as_async_stream_with` takes: a copy of the bytes.
#[derive(Clone, Copy)]
pub struct RawDecoder;

impl<'de> Decode<'de, RawSample> for RawDecoder {
    type Error = Infallible;

    fn decode_bytes(
        self,
        input_bytes: &'de [u8],
        encoding: RepresentationIdentifier,
    ) -> Result<RawSample, Infallible> {
        Ok(RawSample {
            bytes: Bytes::copy_from_slice(input_bytes),
            encoding,
        })
    }
}

impl SerializerAdapter<RawSample> for RawAdapter {
    type Error = Infallible;

    /// Replies are written little-endian (`convention::write_reply`).
    fn output_encoding() -> RepresentationIdentifier {
        RepresentationIdentifier::CDR_LE
    }

    fn to_bytes(value: &RawSample) -> Result<Bytes, Infallible> {
        Ok(value.bytes.clone())
    }
}
