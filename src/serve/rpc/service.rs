//! One ROS 2 service on DDS, server side: each request is read in the convention it arrives in
//! ([`super::convention`]) and answered in the same one.

use std::marker::PhantomData;
use std::time::{Duration, Instant};

use futures::StreamExt;
use ros2_client::dds::rustdds::no_key::{DataWriter, SimpleDataReader};
use ros2_client::dds::rustdds::{
    DomainParticipant, QosPolicies, RepresentationIdentifier, Timestamp, TopicKind,
    WriteOptionsBuilder, GUID,
};
use serde::de::DeserializeOwned;
use serde::Serialize;
use tracing::{debug, warn};

use super::convention::{read_request, write_reply, Convention, Policy, ReplyTo, SampleMeta};
use super::raw::{RawAdapter, RawDecoder, RawSample};

/// The DDS topic and type names of a service (`rq/…Request`, `rr/…Reply`).
#[derive(Clone, Debug)]
pub struct ServiceNames {
    pub request_topic: String,
    pub reply_topic: String,
    pub request_type: String,
    pub reply_type: String,
}

/// Who sent a request, and how to answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Requester {
    pub reply_to: ReplyTo,
    /// The request's writer: the requester's reply reader shares its GUID prefix.
    writer: GUID,
}

impl Requester {
    pub fn convention(&self) -> Convention {
        self.reply_to.convention()
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ServiceError {
    #[error("creating {what}: {message}")]
    Create { what: String, message: String },
    #[error("{service}: reading a request: {message}")]
    Read { service: String, message: String },
    #[error("{service}: {message}")]
    Unreadable { service: String, message: String },
    #[error("{service}: writing a reply: {message}")]
    Write { service: String, message: String },
}

/// How long a reply waits for the requester's reply reader to be discovered. Discovery is not
/// symmetric: a request can arrive before we know the reader its reply must go to (both
/// ROS 2 RMWs wait in the same way).
const REPLY_READER_WAIT: Duration = Duration::from_secs(2);
const DISCOVERY_POLL: Duration = Duration::from_millis(5);

pub struct ServiceServer<Req, Resp> {
    name: String,
    reply_topic: String,
    policy: Policy,
    /// Its discovery database tells whose reply readers are known.
    participant: DomainParticipant,
    requests: SimpleDataReader<RawSample, RawAdapter>,
    replies: DataWriter<RawSample, RawAdapter>,
    types: PhantomData<fn(Req) -> Resp>,
}

impl<Req: DeserializeOwned, Resp: Serialize> ServiceServer<Req, Resp> {
    pub fn new(
        participant: &DomainParticipant,
        names: &ServiceNames,
        qos: &QosPolicies,
        policy: Policy,
    ) -> Result<Self, ServiceError> {
        let create = |what: &str, e: &dyn std::fmt::Debug| ServiceError::Create {
            what: what.to_owned(),
            message: format!("{e:?}"),
        };
        let topic = |name: &str, type_name: &str| {
            participant
                .create_topic(name.into(), type_name.into(), qos, TopicKind::NoKey)
                .map_err(|e| create(name, &e))
        };
        let request_topic = topic(&names.request_topic, &names.request_type)?;
        let reply_topic = topic(&names.reply_topic, &names.reply_type)?;
        let requests = participant
            .create_subscriber(qos)
            .and_then(|s| s.create_simple_datareader_no_key(&request_topic, Some(qos.clone())))
            .map_err(|e| create(&names.request_topic, &e))?;
        let replies = participant
            .create_publisher(qos)
            .and_then(|p| p.create_datawriter_no_key(&reply_topic, Some(qos.clone())))
            .map_err(|e| create(&names.reply_topic, &e))?;
        Ok(ServiceServer {
            name: names.request_topic.clone(),
            reply_topic: names.reply_topic.clone(),
            policy,
            participant: participant.clone(),
            requests,
            replies,
            types: PhantomData,
        })
    }

    /// The next request. Fails for one that cannot be read (the next call reads on).
    pub async fn receive(&self) -> Result<(Requester, Req), ServiceError> {
        let stream = self.requests.as_async_stream_with(RawDecoder);
        futures::pin_mut!(stream);
        let sample = match stream.next().await {
            Some(Ok(sample)) => sample,
            Some(Err(e)) => {
                return Err(ServiceError::Read {
                    service: self.name.clone(),
                    message: format!("{e:?}"),
                })
            }
            None => {
                return Err(ServiceError::Read {
                    service: self.name.clone(),
                    message: "the request stream ended".into(),
                })
            }
        };
        let meta = SampleMeta {
            writer: sample.writer_guid(),
            sequence_number: sample.sequence_number,
            related: sample.related_sample_identity(),
        };
        let raw = sample.into_value();
        let (reply_to, request) = read_request(self.policy, &raw.bytes, raw.encoding, &meta)
            .map_err(|e| ServiceError::Unreadable {
                service: self.name.clone(),
                message: e.to_string(),
            })?;
        debug!(service = %self.name, convention = ?reply_to.convention(), "request");
        Ok((
            Requester {
                reply_to,
                writer: meta.writer,
            },
            request,
        ))
    }

    /// Answers `to` in its convention.
    pub async fn reply(&self, to: &Requester, response: &Resp) -> Result<(), ServiceError> {
        let write_error = |message: String| ServiceError::Write {
            service: self.name.clone(),
            message,
        };
        let (bytes, related) = write_reply(&to.reply_to, response).map_err(write_error)?;
        self.until_reader_beside(to.writer).await;
        let mut options = WriteOptionsBuilder::new().source_timestamp(Timestamp::now());
        if let Some(id) = related {
            options = options.related_sample_identity(id);
        }
        let sample = RawSample {
            bytes: bytes.into(),
            encoding: RepresentationIdentifier::CDR_LE,
        };
        self.replies
            .async_write_with_options(sample, options.build())
            .await
            .map(|_| ())
            .map_err(|e| write_error(format!("{e:?}")))
    }

    /// Waits (up to [`REPLY_READER_WAIT`]) until a reply reader of the participant of
    /// `request_writer` is discovered: the writer matches it on discovery. (The writer's own
    /// match events are no help: RustDDS keeps four and drops the rest.)
    async fn until_reader_beside(&self, request_writer: GUID) {
        let started = Instant::now();
        loop {
            let known = self.participant.discovered_readers().iter().any(|r| {
                r.reader_proxy.remote_reader_guid.prefix == request_writer.prefix
                    && *r.subscription_topic_data.topic_name() == self.reply_topic
            });
            if known {
                return;
            }
            if started.elapsed() >= REPLY_READER_WAIT {
                warn!(service = %self.name, "replying before the requester's reply reader was discovered");
                return;
            }
            smol::Timer::after(DISCOVERY_POLL).await;
        }
    }
}
