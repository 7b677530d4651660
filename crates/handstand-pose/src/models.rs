//! The three networks, from the committed ONNX files (converted from MediaPipe's `.tflite`,
//! see `models/README.md`), each built once into an optimized tract plan with a fixed input shape.

use crate::{LandmarkModel, PoseError};
use std::sync::Arc;
use tract_onnx::prelude::*;

static DETECTOR_ONNX: &[u8] = include_bytes!("../models/pose_detection.onnx");
static LANDMARK_FULL_ONNX: &[u8] = include_bytes!("../models/pose_landmark_full.onnx");
static LANDMARK_LITE_ONNX: &[u8] = include_bytes!("../models/pose_landmark_lite.onnx");

/// The detector's input side, in pixels.
pub(crate) const DETECTOR_INPUT_PX: usize = 224;

type Plan = Arc<TypedSimplePlan>;

/// An optimized plan and the network's name for messages.
pub(crate) struct Network {
    name: &'static str,
    plan: Plan,
    input_shape: [usize; 4],
}

impl Network {
    /// Builds `bytes` with input `[1, side, side, 3]`, keeping only `outputs` (by name: the
    /// parts of the graph that only feed the others are pruned), run by `threads` threads.
    fn build(
        name: &'static str,
        bytes: &[u8],
        side: usize,
        outputs: &[&str],
        threads: usize,
    ) -> Result<Network, PoseError> {
        let error = |e: TractError| PoseError::Model {
            network: name,
            message: format!("{e:#}"),
        };
        let input_shape = [1, side, side, 3];
        let mut model = tract_onnx::onnx()
            .model_for_read(&mut &bytes[..])
            .map_err(error)?
            .with_input_fact(0, f32::fact(input_shape).into())
            .map_err(error)?;
        model.select_outputs_by_name(outputs).map_err(error)?;
        let optimized = model.into_optimized().map_err(error)?;
        let options = RunOptions {
            executor: (threads > 1).then(|| multithread::Executor::multithread(threads)),
            ..RunOptions::default()
        };
        let plan = optimized
            .into_runnable_with_options(&options)
            .map_err(error)?;
        Ok(Network {
            name,
            plan,
            input_shape,
        })
    }

    /// Runs the network on one NHWC image tensor; the outputs in the order they were kept.
    pub(crate) fn run(&self, input: &[f32]) -> Result<TVec<TValue>, PoseError> {
        let error = |e: TractError| PoseError::Model {
            network: self.name,
            message: format!("{e:#}"),
        };
        let tensor = Tensor::from_shape(&self.input_shape, input).map_err(error)?;
        self.plan.run(tvec!(tensor.into_tvalue())).map_err(error)
    }

    pub(crate) fn name(&self) -> &'static str {
        self.name
    }
}

/// The slice of an output tensor, checked to hold `len` values.
pub(crate) fn output<'t>(
    network: &Network,
    outputs: &'t [TValue],
    index: usize,
    len: usize,
) -> Result<&'t [f32], PoseError> {
    let error = |message: String| PoseError::Model {
        network: network.name(),
        message,
    };
    let tensor = outputs
        .get(index)
        .ok_or_else(|| error(format!("no output {index}")))?;
    let values = tensor
        .try_as_plain_ram()
        .and_then(|view| view.as_slice::<f32>())
        .map_err(|e| error(format!("output {index}: {e:#}")))?;
    if values.len() != len {
        return Err(error(format!(
            "output {index} has {} values, expected {len}",
            values.len()
        )));
    }
    Ok(values)
}

/// The detector and the chosen landmark network.
pub(crate) struct Networks {
    pub detector: Network,
    pub landmarks: Network,
}

impl Networks {
    pub(crate) fn build(model: LandmarkModel, threads: usize) -> Result<Networks, PoseError> {
        let detector = Network::build(
            "pose_detection",
            DETECTOR_ONNX,
            DETECTOR_INPUT_PX,
            &["boxes", "scores"],
            threads,
        )?;
        let (name, bytes) = match model {
            LandmarkModel::Full => ("pose_landmark_full", LANDMARK_FULL_ONNX),
            LandmarkModel::Lite => ("pose_landmark_lite", LANDMARK_LITE_ONNX),
        };
        // The world landmarks (metres about the hips) are not used: their head is pruned.
        let landmarks = Network::build(
            name,
            bytes,
            crate::landmarks::LANDMARK_INPUT_PX,
            &["landmarks", "pose_flag", "heatmap"],
            threads,
        )?;
        Ok(Networks {
            detector,
            landmarks,
        })
    }
}
