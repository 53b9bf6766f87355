//! Requests laid out byte by byte as each RMW writes them (not through this module's
//! encoder), read back, and the replies checked at the byte level.

use super::*;
use crate::serve::msgs::PickGoal;
use ros2_client::action::{GetResultRequest, SendGoalRequest, SendGoalResponse};
use ros2_client::builtin_interfaces::Time;

const LE: RepresentationIdentifier = RepresentationIdentifier::CDR_LE;
const BE: RepresentationIdentifier = RepresentationIdentifier::CDR_BE;

fn guid(last: u8) -> GUID {
    let mut bytes = [0x10; 16];
    bytes[15] = last;
    GUID::from_bytes(bytes)
}

fn meta(related: Option<SampleIdentity>) -> SampleMeta {
    SampleMeta {
        writer: guid(0x03),
        sequence_number: SequenceNumber::from(9_i64),
        related,
    }
}

/// A goal id as 16 raw bytes, and its lower-case hex (how `UUID` prints).
const GOAL_ID: [u8; 16] = [0xde, 0xad, 0xbe, 0xef, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11];
const GOAL_ID_HEX: &str = "deadbeef000102030405060708090a0b";

/// `Pick_SendGoal_Request_` in little-endian CDR: goal id, then the goal's fields with their
/// alignment (string length u32, bytes and NUL; u32; bool; pad to 8; f64).
fn send_goal_body() -> Vec<u8> {
    let mut b = GOAL_ID.to_vec();
    let name = b"011_banana\0";
    b.extend((name.len() as u32).to_le_bytes());
    b.extend(name);
    b.resize(b.len().next_multiple_of(4), 0);
    b.extend(3_u32.to_le_bytes());
    b.push(1);
    b.resize(b.len().next_multiple_of(8), 0);
    b.extend(12.5_f64.to_le_bytes());
    b
}

fn cyclone_header(client: u64, sequence: i64) -> Vec<u8> {
    let mut b = client.to_le_bytes().to_vec();
    b.extend(sequence.to_le_bytes());
    b
}

type SendGoal = SendGoalRequest<PickGoal>;

#[test]
fn a_fast_dds_request_is_plain_and_answered_to_its_reply_reader() {
    // rmw_fastrtps_cpp: plain payload, related_sample_identity = (reply reader, unknown).
    let related = SampleIdentity {
        writer_guid: guid(0x04),
        sequence_number: SequenceNumber::UNKNOWN,
    };
    let (to, request): (ReplyTo, SendGoal) =
        read_request(Policy::Detect, &send_goal_body(), LE, &meta(Some(related))).unwrap();
    assert_eq!(format!("{:?}", request.goal_id), GOAL_ID_HEX);
    assert_eq!(request.goal.object_name, "011_banana");
    assert_eq!(
        (request.goal.max_attempts, request.goal.plan_only),
        (3, true)
    );
    assert_eq!(request.goal.time_limit, 12.5);
    assert_eq!(
        to,
        ReplyTo::Plain(SampleIdentity {
            writer_guid: guid(0x04),
            sequence_number: SequenceNumber::from(9_i64),
        })
    );
}

#[test]
fn a_plain_request_without_related_identity_is_answered_to_its_writer() {
    let (to, _): (ReplyTo, GetResultRequest) =
        read_request(Policy::Detect, &GOAL_ID, LE, &meta(None)).unwrap();
    assert_eq!(
        to,
        ReplyTo::Plain(SampleIdentity {
            writer_guid: guid(0x03),
            sequence_number: SequenceNumber::from(9_i64),
        })
    );
}

#[test]
fn a_cyclone_request_is_told_by_its_header() {
    for body in [send_goal_body(), GOAL_ID.to_vec()] {
        let mut payload = cyclone_header(0x1122_3344_5566_7788, 42);
        payload.extend(&body);
        let header = CycloneHeader {
            client: 0x1122_3344_5566_7788,
            sequence: 42,
        };
        if body.len() == 16 {
            let (to, request): (ReplyTo, GetResultRequest) =
                read_request(Policy::Detect, &payload, LE, &meta(None)).unwrap();
            assert_eq!(to, ReplyTo::CycloneHeader(header));
            assert_eq!(format!("{:?}", request.goal_id), GOAL_ID_HEX);
        } else {
            let (to, request): (ReplyTo, SendGoal) =
                read_request(Policy::Detect, &payload, LE, &meta(None)).unwrap();
            assert_eq!(to, ReplyTo::CycloneHeader(header));
            assert_eq!(request.goal.object_name, "011_banana");
        }
    }
}

#[test]
fn a_cyclone_reply_starts_with_the_request_header_and_carries_no_related_identity() {
    let header = CycloneHeader {
        client: 0x1122_3344_5566_7788,
        sequence: 42,
    };
    let response = SendGoalResponse {
        accepted: true,
        stamp: Time::new(5, 6),
    };
    let (bytes, related) = write_reply(&ReplyTo::CycloneHeader(header), &response).unwrap();
    assert_eq!(related, None);
    let mut want = cyclone_header(0x1122_3344_5566_7788, 42);
    want.push(1); // accepted, then the stamp aligned to 4
    want.extend([0, 0, 0]);
    want.extend(5_i32.to_le_bytes());
    want.extend(6_u32.to_le_bytes());
    assert_eq!(bytes, want);
}

#[test]
fn a_big_endian_cyclone_header_is_answered_with_the_same_numbers() {
    let mut payload = 0x0102_0304_0506_0708_u64.to_be_bytes().to_vec();
    payload.extend(77_i64.to_be_bytes());
    payload.extend(GOAL_ID);
    let (to, _): (ReplyTo, GetResultRequest) =
        read_request(Policy::Detect, &payload, BE, &meta(None)).unwrap();
    let (bytes, _) = write_reply(&to, &0_u8).unwrap();
    assert_eq!(&bytes[..16], cyclone_header(0x0102_0304_0506_0708, 77));
}

#[test]
fn a_plain_reply_is_the_response_alone_with_the_identity_beside_it() {
    let id = SampleIdentity {
        writer_guid: guid(0x04),
        sequence_number: SequenceNumber::from(9_i64),
    };
    let (bytes, related) = write_reply(&ReplyTo::Plain(id), &7_u32).unwrap();
    assert_eq!(bytes, 7_u32.to_le_bytes());
    assert_eq!(related, Some(id));
}

#[test]
fn garbage_is_refused_with_what_each_convention_made_of_it() {
    for payload in [vec![], vec![0xff; 5], vec![0xff; 100]] {
        let err = read_request::<SendGoal>(Policy::Detect, &payload, LE, &meta(None)).unwrap_err();
        assert_eq!(err.len, payload.len());
        let text = err.to_string();
        assert!(
            text.contains("Plain") && text.contains("CycloneHeader"),
            "{text}"
        );
    }
}

#[test]
fn a_fixed_convention_reads_only_its_own_layout() {
    let mut cyclone = cyclone_header(1, 2);
    cyclone.extend(GOAL_ID);
    let err = read_request::<GetResultRequest>(
        Policy::Fixed(Convention::Plain),
        &cyclone,
        LE,
        &meta(None),
    )
    .unwrap_err();
    assert!(err.to_string().contains("16 bytes left over"), "{err}");
    let (to, _): (ReplyTo, GetResultRequest) = read_request(
        Policy::Fixed(Convention::CycloneHeader),
        &cyclone,
        LE,
        &meta(None),
    )
    .unwrap();
    assert_eq!(to.convention(), Convention::CycloneHeader);
}

#[test]
fn a_payload_both_readings_fit_goes_by_the_related_identity() {
    // A byte sequence whose first u32 counts everything after it: as a plain `Vec<u8>` it is
    // 20 bytes of data; after a 16-byte header it is 4 bytes of data.
    let mut payload = 20_u32.to_le_bytes().to_vec();
    payload.extend([0; 12]);
    payload.extend(4_u32.to_le_bytes());
    payload.extend([1, 2, 3, 4]);
    let related = Some(SampleIdentity {
        writer_guid: guid(0x04),
        sequence_number: SequenceNumber::UNKNOWN,
    });
    let (to, data): (ReplyTo, Vec<u8>) =
        read_request(Policy::Detect, &payload, LE, &meta(related)).unwrap();
    assert_eq!((to.convention(), data.len()), (Convention::Plain, 20));
    let (to, data): (ReplyTo, Vec<u8>) =
        read_request(Policy::Detect, &payload, LE, &meta(None)).unwrap();
    assert_eq!(
        (to.convention(), data),
        (Convention::CycloneHeader, vec![1, 2, 3, 4])
    );
}

#[test]
fn the_basic_mapping_round_trips_its_header() {
    let id = SampleIdentity {
        writer_guid: guid(0x05),
        sequence_number: SequenceNumber::from(3_i64),
    };
    let header = BasicRequestHeader {
        request_id: id,
        instance_name: String::new(),
    };
    let mut payload = Vec::new();
    to_writer_with_rep_id(&mut payload, &header, LE).unwrap();
    payload.extend(GOAL_ID);
    let (to, _): (ReplyTo, GetResultRequest) = read_request(
        Policy::Fixed(Convention::BasicHeader),
        &payload,
        LE,
        &meta(None),
    )
    .unwrap();
    assert_eq!(to, ReplyTo::BasicHeader(id));
    let (bytes, related) = write_reply(&to, &1_u8).unwrap();
    assert_eq!(related, Some(id));
    // related id (24 bytes), exception code 0, then the response.
    assert_eq!(bytes.len(), 24 + 4 + 1);
    assert_eq!(&bytes[24..], [0, 0, 0, 0, 1]);
}
