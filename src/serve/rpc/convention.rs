//! How a ROS 2 request names itself, per RMW, and how its reply must name it back.
//!
//! - **Plain** (`rmw_fastrtps_cpp`, Connext's extended mapping, ros2-client's `Enhanced`): the
//!   payload is the request alone; the request id travels beside it. Fast DDS puts its reply
//!   reader's GUID in the `related_sample_identity` inline QoS (sequence number unknown); the
//!   id is then (that GUID, or the request writer's GUID when absent; the request's own
//!   sequence number). The reply carries the id in its `related_sample_identity`, which is
//!   what a Fast DDS client filters on (the GUID must be its reply reader's or its request
//!   writer's).
//! - **Cyclone header** (`rmw_cyclonedds_cpp`, ros2-client's `Cyclone`): the payload starts with
//!   a 16-byte header, a 64-bit client id and a 64-bit sequence number; the reply starts with
//!   the same header, which is what a Cyclone client filters on.
//! - **Basic header** (RPC over DDS basic mapping): a `SampleIdentity` and an instance name
//!   before the request; the reply starts with the related `SampleIdentity` and an exception
//!   code. Only as a configured override: no ROS 2 default RMW speaks it.
//!
//! Detection decodes the payload both ways (plain, Cyclone header) and keeps the reading that
//! consumes the whole payload: the header adds 16 bytes, so at most one of them fits except
//! for payloads built to fit both; then a `related_sample_identity` (what Fast DDS sends)
//! decides for plain.

use ros2_client::dds::rustdds::rpc::SampleIdentity;
use ros2_client::dds::rustdds::serialization::{
    deserialize_from_cdr_with_rep_id, to_writer_with_rep_id,
};
use ros2_client::dds::rustdds::{RepresentationIdentifier, SequenceNumber, GUID};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The request/reply conventions a request can arrive in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    Plain,
    CycloneHeader,
    BasicHeader,
}

/// How the server reads requests: detected per request, or one convention for all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Policy {
    Detect,
    Fixed(Convention),
}

/// What a request sample carried besides its payload.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleMeta {
    pub writer: GUID,
    pub sequence_number: SequenceNumber,
    pub related: Option<SampleIdentity>,
}

/// Who asked, in the convention the reply must use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReplyTo {
    /// Plain reply whose `related_sample_identity` is this.
    Plain(SampleIdentity),
    /// The Cyclone header, echoed.
    CycloneHeader(CycloneHeader),
    /// Basic reply header with this related request id.
    BasicHeader(SampleIdentity),
}

impl ReplyTo {
    pub fn convention(&self) -> Convention {
        match self {
            ReplyTo::Plain(_) => Convention::Plain,
            ReplyTo::CycloneHeader(_) => Convention::CycloneHeader,
            ReplyTo::BasicHeader(_) => Convention::BasicHeader,
        }
    }
}

/// `rmw_cyclonedds_cpp`'s request header: the client's id for its request writer and the
/// request's sequence number, both 64-bit in the payload's byte order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CycloneHeader {
    pub client: u64,
    pub sequence: i64,
}

/// The basic mapping's request header (RPC over DDS 7.5.1.1.1).
#[derive(Serialize, Deserialize)]
struct BasicRequestHeader {
    request_id: SampleIdentity,
    instance_name: String,
}

/// The basic mapping's reply header; the exception code is always 0 (REMOTE_EX_OK).
#[derive(Serialize)]
struct BasicReplyHeader {
    related_request_id: SampleIdentity,
    remote_exception_code: u32,
}

/// A request payload no convention reads.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("a {len}-byte {encoding:?} payload read by no request convention ({tried})")]
pub struct UnreadableRequest {
    pub len: usize,
    pub encoding: RepresentationIdentifier,
    /// What each convention tried made of it.
    pub tried: String,
}

/// Bytes after the value that may be there: serialized payloads are padded to 4 bytes.
const MAX_PADDING: usize = 3;

/// Decodes `bytes` as exactly one `T` (bar the padding).
fn decode_exact<T: DeserializeOwned>(
    bytes: &[u8],
    encoding: RepresentationIdentifier,
) -> Result<T, String> {
    let (value, used) =
        deserialize_from_cdr_with_rep_id::<T>(bytes, encoding).map_err(|e| e.to_string())?;
    match bytes.len() - used {
        rest if rest <= MAX_PADDING => Ok(value),
        rest => Err(format!("{rest} bytes left over")),
    }
}

/// Decodes a header `H` and then exactly one `T`, whose CDR alignment starts afresh after the
/// header (as the RMWs write it; Cyclone's 16 bytes keep it anyway).
fn decode_after_header<H: DeserializeOwned, T: DeserializeOwned>(
    bytes: &[u8],
    encoding: RepresentationIdentifier,
) -> Result<(H, T), String> {
    let (header, used) =
        deserialize_from_cdr_with_rep_id::<H>(bytes, encoding).map_err(|e| e.to_string())?;
    Ok((header, decode_exact(&bytes[used..], encoding)?))
}

fn plain_reply_to(meta: &SampleMeta) -> SampleIdentity {
    let writer_guid = match meta.related {
        Some(r) if r.writer_guid != GUID::GUID_UNKNOWN => r.writer_guid,
        _ => meta.writer,
    };
    let sequence_number = match meta.related {
        Some(r) if r.sequence_number != SequenceNumber::UNKNOWN => r.sequence_number,
        _ => meta.sequence_number,
    };
    SampleIdentity {
        writer_guid,
        sequence_number,
    }
}

fn read_as<T: DeserializeOwned>(
    convention: Convention,
    payload: &[u8],
    encoding: RepresentationIdentifier,
    meta: &SampleMeta,
) -> Result<(ReplyTo, T), String> {
    match convention {
        Convention::Plain => decode_exact(payload, encoding)
            .map(|request| (ReplyTo::Plain(plain_reply_to(meta)), request)),
        Convention::CycloneHeader => decode_after_header::<CycloneHeader, T>(payload, encoding)
            .map(|(header, request)| (ReplyTo::CycloneHeader(header), request)),
        Convention::BasicHeader => decode_after_header::<BasicRequestHeader, T>(payload, encoding)
            .map(|(header, request)| (ReplyTo::BasicHeader(header.request_id), request)),
    }
}

/// Reads one request under `policy`: the request, and whom to reply to in which convention.
pub fn read_request<T: DeserializeOwned>(
    policy: Policy,
    payload: &[u8],
    encoding: RepresentationIdentifier,
    meta: &SampleMeta,
) -> Result<(ReplyTo, T), UnreadableRequest> {
    let unreadable = |tried: String| UnreadableRequest {
        len: payload.len(),
        encoding,
        tried,
    };
    match policy {
        Policy::Fixed(convention) => read_as(convention, payload, encoding, meta)
            .map_err(|e| unreadable(format!("{convention:?}: {e}"))),
        Policy::Detect => {
            let plain = read_as(Convention::Plain, payload, encoding, meta);
            let cyclone = read_as(Convention::CycloneHeader, payload, encoding, meta);
            match (plain, cyclone) {
                (Ok(plain), Ok(cyclone)) => Ok(if meta.related.is_some() {
                    plain
                } else {
                    cyclone
                }),
                (Ok(read), Err(_)) | (Err(_), Ok(read)) => Ok(read),
                (Err(p), Err(c)) => Err(unreadable(format!("Plain: {p}; CycloneHeader: {c}"))),
            }
        }
    }
}

/// The reply payload (little-endian CDR) for `to`, and the `related_sample_identity` to send
/// with it.
pub fn write_reply<T: Serialize>(
    to: &ReplyTo,
    response: &T,
) -> Result<(Vec<u8>, Option<SampleIdentity>), String> {
    let le = RepresentationIdentifier::CDR_LE;
    let mut bytes = Vec::new();
    let related = match to {
        ReplyTo::Plain(id) => Some(*id),
        ReplyTo::CycloneHeader(header) => {
            to_writer_with_rep_id(&mut bytes, header, le).map_err(|e| e.to_string())?;
            None
        }
        ReplyTo::BasicHeader(id) => {
            let header = BasicReplyHeader {
                related_request_id: *id,
                remote_exception_code: 0,
            };
            to_writer_with_rep_id(&mut bytes, &header, le).map_err(|e| e.to_string())?;
            Some(*id)
        }
    };
    to_writer_with_rep_id(&mut bytes, response, le).map_err(|e| e.to_string())?;
    Ok((bytes, related))
}

#[cfg(test)]
mod tests;
