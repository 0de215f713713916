//! Running a job in one process: a server, its relay and K local clients,
//! each with its own renderer instance (so its own ambient replica) and
//! threads. This is what `render --strategy ... --clients K` uses, and what
//! the tests drive. Must be called inside an actix `System`.

use std::sync::Arc;

use actix::prelude::*;

use crate::client::{Client, ClientConfig};
use crate::job::{Job, JobError};
use crate::renderer::PieceRenderer;
use crate::server::{JobOutput, Server, ServerConfig, ServerHandle};

/// A started local job: the server, its clients, and the outcome to await.
pub struct LocalJob<R: PieceRenderer> {
    /// The server.
    pub handle: ServerHandle,
    /// The clients, in admission order.
    pub clients: Vec<Addr<Client<R>>>,
}

impl<R: PieceRenderer> LocalJob<R> {
    /// Starts the server and one client per renderer.
    pub fn start(
        job: &Job,
        server: ServerConfig,
        renderers: Vec<Arc<R>>,
        client: &ClientConfig,
    ) -> Result<LocalJob<R>, JobError> {
        let handle = Server::start(job, server)?;
        let clients = renderers
            .into_iter()
            .enumerate()
            .map(|(i, r)| {
                let cfg = ClientConfig {
                    name: format!("{}-{i}", client.name),
                    ..client.clone()
                };
                Client::new(r, cfg, handle.server.clone(), handle.relay.clone()).start()
            })
            .collect();
        Ok(LocalJob { handle, clients })
    }

    /// Waits for the job to end.
    pub async fn finish(self) -> Result<JobOutput, JobError> {
        self.handle.done.await.map_err(|_| JobError::ServerGone)?
    }
}

/// Runs `job` on one local client per renderer and returns the frames.
pub async fn run_local<R: PieceRenderer>(
    job: &Job,
    server: ServerConfig,
    renderers: Vec<Arc<R>>,
    client: &ClientConfig,
) -> Result<JobOutput, JobError> {
    LocalJob::start(job, server, renderers, client)?
        .finish()
        .await
}
