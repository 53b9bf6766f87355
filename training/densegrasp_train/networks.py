"""The DenseFusion networks: segmentation, pose estimator (with the paper's ablations as
options) and the iterative refiner. Module names mirror the reference implementation
(j96w/DenseFusion lib/network.py, lib/pspnet.py) so its checkpoints import by renaming.
Shapes: B objects, N points, S crop side, E embedding channels, K classes (objects)."""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from .config import EmbeddingConfig, ModelConfig, SegmentationConfig
from .geometry import normalise_quaternion

PSP_SIZES = (1, 2, 3, 6)


# ---------------------------------------------------------------- colour embedding (PSPNet)
class BasicBlock(nn.Module):
    """ResNet basic block without normalisation, as the reference's extractor."""

    def __init__(self, inplanes: int, planes: int, stride: int = 1, dilation: int = 1):
        super().__init__()
        self.conv1 = nn.Conv2d(inplanes, planes, 3, stride, dilation, dilation, bias=False)
        self.conv2 = nn.Conv2d(planes, planes, 3, 1, dilation, dilation, bias=False)
        self.downsample = None
        if stride != 1 or inplanes != planes:
            self.downsample = nn.Sequential(nn.Conv2d(inplanes, planes, 1, stride, bias=False))

    def forward(self, x):
        residual = x if self.downsample is None else self.downsample(x)
        out = self.conv2(F.relu(self.conv1(x)))
        return F.relu(out + residual)


class ResNetEncoder(nn.Module):
    """ResNet-18 layout with output stride 8 (layers 3 and 4 dilated, stride 1)."""

    def __init__(self, widths: list[int], blocks: list[int]):
        super().__init__()
        self.conv1 = nn.Conv2d(3, widths[0], 7, 2, 3, bias=False)
        self.maxpool = nn.MaxPool2d(3, 2, 1)
        strides, dilations = (1, 2, 1, 1), (1, 1, 2, 4)
        inplanes = widths[0]
        for k, (planes, count) in enumerate(zip(widths, blocks, strict=True)):
            # The reference gives the first block of a layer dilation 1, the others the layer's.
            layer = [BasicBlock(inplanes, planes, strides[k])]
            layer += [BasicBlock(planes, planes, dilation=dilations[k]) for _ in range(count - 1)]
            setattr(self, f"layer{k + 1}", nn.Sequential(*layer))
            inplanes = planes

    def forward(self, x):
        x = self.maxpool(F.relu(self.conv1(x)))
        return self.layer4(self.layer3(self.layer2(self.layer1(x))))


def adaptive_pool_matrix(in_size: int, out_size: int, like: torch.Tensor) -> torch.Tensor:
    """[out, in] averaging weights identical to adaptive average pooling. As a matrix product
    it exports to ONNX for any sizes (ONNX has no adaptive pooling of non-divisible sizes)."""
    weights = torch.zeros(out_size, in_size, dtype=like.dtype, device=like.device)
    for i in range(out_size):
        start = (i * in_size) // out_size
        end = -((-(i + 1) * in_size) // out_size)
        weights[i, start:end] = 1.0 / (end - start)
    return weights


class PSPModule(nn.Module):
    def __init__(self, features: int, out_features: int):
        super().__init__()
        self.stages = nn.ModuleList(
            nn.Sequential(nn.Identity(), nn.Conv2d(features, features, 1, bias=False))
            for _ in PSP_SIZES
        )
        self.bottleneck = nn.Conv2d(features * (len(PSP_SIZES) + 1), out_features, 1)

    def forward(self, feats):
        h, w = feats.shape[2], feats.shape[3]
        priors = []
        for size, stage in zip(PSP_SIZES, self.stages, strict=True):
            pooled = (
                adaptive_pool_matrix(h, size, feats)
                @ feats
                @ adaptive_pool_matrix(w, size, feats).T
            )
            prior = stage(pooled)
            priors.append(F.interpolate(prior, size=(h, w), mode="bilinear", align_corners=False))
        return F.relu(self.bottleneck(torch.cat(priors + [feats], 1)))


class PSPUpsample(nn.Module):
    def __init__(self, in_channels: int, out_channels: int):
        super().__init__()
        self.conv = nn.Sequential(
            nn.Upsample(scale_factor=2, mode="bilinear", align_corners=True),
            nn.Conv2d(in_channels, out_channels, 3, padding=1),
            nn.PReLU(),
        )

    def forward(self, x):
        return self.conv(x)


class ColourEmbedding(nn.Module):
    """RGB crop [B, 3, S, S] (S divisible by 8) and chosen pixels [B, N] (flat indices) →
    the per-pixel embedding at those pixels, [B, E, N]."""

    def __init__(self, cfg: EmbeddingConfig):
        super().__init__()
        self.feats = ResNetEncoder(cfg.widths, cfg.blocks)
        self.psp = PSPModule(cfg.widths[-1], cfg.psp_out)
        self.drop_1 = nn.Dropout2d(0.3 if cfg.dropout else 0.0)
        self.up_1 = PSPUpsample(cfg.psp_out, cfg.up[0])
        self.up_2 = PSPUpsample(cfg.up[0], cfg.up[1])
        self.up_3 = PSPUpsample(cfg.up[1], cfg.up[2])
        self.drop_2 = nn.Dropout2d(0.15 if cfg.dropout else 0.0)
        self.final = nn.Sequential(nn.Conv2d(cfg.up[2], cfg.dim, 1))
        self.log_softmax = cfg.log_softmax

    def forward(self, x, choose):
        p = self.drop_1(self.psp(self.feats(x)))
        p = self.drop_2(self.up_1(p))
        p = self.drop_2(self.up_2(p))
        # Only N of the S² pixels are used: the last 3×3 convolution is evaluated at those
        # pixels and the per-pixel layers after it run on them alone (same values, a tenth of
        # the work at N = 500, S = 80).
        upsample, conv, prelu = self.up_3.conv
        p = prelu(conv_at(conv, upsample(p), choose))
        p = pointwise(self.final[0], p)
        return F.log_softmax(p, dim=1) if self.log_softmax else p


def conv_at(conv: nn.Conv2d, x: torch.Tensor, choose: torch.Tensor) -> torch.Tensor:
    """`conv` (k×k, stride 1, padding k // 2) of x [B, C, H, W] at the flat pixel indices
    choose [B, N] only → [B, out, N]: each pixel's k² neighbours gathered, one matrix product."""
    b, c, _, w = x.shape
    k = conv.kernel_size[0]
    r = k // 2
    padded = F.pad(x, (r, r, r, r)).reshape(b, c, -1)
    row = w + 2 * r
    centre = (choose // w + r) * row + choose % w + r
    taps = torch.tensor(
        [dy * row + dx for dy in range(-r, r + 1) for dx in range(-r, r + 1)],
        device=choose.device,
    )
    index = (taps[None, :, None] + centre[:, None, :]).reshape(b, 1, -1)
    patches = torch.gather(padded, 2, index.expand(b, c, -1)).reshape(b, c * k * k, -1)
    return pointwise(conv, patches)


def pointwise(layer: nn.Conv1d | nn.Conv2d, x: torch.Tensor) -> torch.Tensor:
    """A convolution's weights [out, in, …] applied to columns x [B, in·…, L] as one matrix
    product: a 1×1 convolution per point, or a k×k one on gathered patches."""
    return torch.matmul(layer.weight.flatten(1), x) + layer.bias[:, None]


# ---------------------------------------------------------------- fusion and heads
class PointConv(nn.Conv1d):
    """A 1×1 Conv1d (the reference's per-point MLP layer, same parameters) computed as a
    matrix product: on the CPU, torch runs Conv1d through a slow im2col path."""

    def __init__(self, in_channels: int, out_channels: int):
        super().__init__(in_channels, out_channels, 1)

    def forward(self, x):
        return pointwise(self, x)


class DenseFusionFeat(nn.Module):
    """Per-point geometry (PointNet) and colour features fused at two levels, plus a global
    feature from a shared MLP and average pooling. `refiner=True` is the refiner's variant
    (both levels feed the MLP, output only the pooled global feature)."""

    def __init__(self, cfg: ModelConfig, refiner: bool = False):
        super().__init__()
        (g0, g1), (c0, c1), (f0, f1) = cfg.geometry, cfg.colour, cfg.fusion
        e = cfg.embedding.dim
        self.conv1, self.conv2 = PointConv(3, g0), PointConv(g0, g1)
        self.e_conv1, self.e_conv2 = PointConv(e, c0), PointConv(c0, c1)
        mlp_in = g0 + c0 + g1 + c1 if refiner else g1 + c1
        self.conv5, self.conv6 = PointConv(mlp_in, f0), PointConv(f0, f1)
        self.refiner = refiner

    def levels(self, x, emb):
        """x [B, 3, N], emb [B, E, N] → level-1 and level-2 per-point features."""
        x1, e1 = F.relu(self.conv1(x)), F.relu(self.e_conv1(emb))
        x2, e2 = F.relu(self.conv2(x1)), F.relu(self.e_conv2(e1))
        return (x1, e1), (x2, e2)

    def forward(self, x, emb):
        (x1, e1), (x2, e2) = self.levels(x, emb)
        level1, level2 = torch.cat([x1, e1], 1), torch.cat([x2, e2], 1)
        mlp_in = torch.cat([level1, level2], 1) if self.refiner else level2
        global_feat = F.relu(self.conv6(F.relu(self.conv5(mlp_in)))).mean(2, keepdim=True)
        if self.refiner:
            return global_feat.squeeze(2)
        n = x.shape[2]
        return torch.cat([level1, level2, global_feat.expand(-1, -1, n)], 1)


def head(in_dim: int, widths: list[int], out_dim: int) -> nn.ModuleList:
    """Shared per-point MLP (1×1 convolutions) ending in `out_dim` channels."""
    dims = [in_dim, *widths, out_dim]
    return nn.ModuleList(PointConv(a, b) for a, b in zip(dims[:-1], dims[1:], strict=True))


def run_head(layers: nn.ModuleList, x):
    for layer in layers[:-1]:
        x = F.relu(layer(x))
    return layers[-1](x)


def select_class(x: torch.Tensor, obj_index: torch.Tensor, channels: int) -> torch.Tensor:
    """[B, K·channels, L] → the rows of each sample's class, [B, L, channels]."""
    b, _, length = x.shape
    x = x.view(b, -1, channels, length)
    index = obj_index.view(b, 1, 1, 1).expand(b, 1, channels, length)
    return torch.gather(x, 1, index).squeeze(1).transpose(1, 2)


class PoseEstimator(nn.Module):
    """Inputs: rgb_crop [B, 3, S, S], points [B, N, 3] (camera frame, m), choose [B, N]
    (flat crop pixel index), obj_index [B] (0-based class). Outputs: rotation [B, N, 4]
    unit (w, x, y, z), translation [B, N, 3] absolute, confidence [B, N], embedding [B, E, N].

    variant: per-pixel/iterative — dense fusion, one prediction per point; single — dense
    fusion, one prediction from the global feature; pointfusion — global fusion: the
    PointNet max-pooled geometry feature concatenated with the mean colour feature."""

    def __init__(self, cfg: ModelConfig, num_objects: int):
        super().__init__()
        self.variant = cfg.variant
        self.num_objects = num_objects
        self.cnn = ColourEmbedding(cfg.embedding)
        self.feat = DenseFusionFeat(cfg)
        (g0, g1), (c0, c1), (_, f1) = cfg.geometry, cfg.colour, cfg.fusion
        in_dim = {"pointfusion": g1 + c1, "single": f1}.get(self.variant, g0 + c0 + g1 + c1 + f1)
        self.head_r = head(in_dim, cfg.heads, num_objects * 4)
        self.head_t = head(in_dim, cfg.heads, num_objects * 3)
        self.head_c = head(in_dim, cfg.heads, num_objects)

    def features(self, x, emb):
        if self.variant == "pointfusion":
            _, (x2, e2) = self.feat.levels(x, emb)
            return torch.cat([x2.amax(2, keepdim=True), e2.mean(2, keepdim=True)], 1)
        fused = self.feat(x, emb)
        if self.variant == "single":
            return fused[:, -self.feat.conv6.out_channels :, :1]
        return fused

    def forward(self, rgb_crop, points, choose, obj_index):
        b, n = points.shape[:2]
        emb = self.cnn(rgb_crop, choose)
        feat = self.features(points.transpose(1, 2), emb)
        rotation = normalise_quaternion(select_class(run_head(self.head_r, feat), obj_index, 4))
        offset = select_class(run_head(self.head_t, feat), obj_index, 3)
        confidence = torch.sigmoid(select_class(run_head(self.head_c, feat), obj_index, 1))
        confidence = confidence.squeeze(-1)
        if feat.shape[2] == 1:  # one prediction per object: every point carries it
            rotation = rotation.expand(b, n, 4)
            offset = points.mean(1, keepdim=True) + offset
            translation = offset.expand(b, n, 3)
            confidence = confidence.expand(b, n)
        else:
            translation = points + offset
        return rotation, translation, confidence, emb


class PoseRefiner(nn.Module):
    """Inputs: points [B, N, 3] in the current object frame, embedding [B, E, N], obj_index
    [B]. Outputs the residual pose: rotation [B, 4] unit (w, x, y, z), translation [B, 3]."""

    def __init__(self, cfg: ModelConfig, num_objects: int):
        super().__init__()
        self.feat = DenseFusionFeat(cfg, refiner=True)
        dims = [cfg.fusion[1], *cfg.refiner_heads]
        self.head_r = nn.ModuleList(
            nn.Linear(a, b) for a, b in zip(dims, [*dims[1:], num_objects * 4], strict=True)
        )
        self.head_t = nn.ModuleList(
            nn.Linear(a, b) for a, b in zip(dims, [*dims[1:], num_objects * 3], strict=True)
        )
        # Start at the identity residual: from a random initial rotation the refiner settled in
        # a half-turn minimum (its first iteration flipped the banana, its second turned it back).
        nn.init.zeros_(self.head_r[-1].weight)
        nn.init.zeros_(self.head_t[-1].weight)
        nn.init.zeros_(self.head_t[-1].bias)
        with torch.no_grad():
            self.head_r[-1].bias.copy_(torch.tensor([1.0, 0.0, 0.0, 0.0]).repeat(num_objects))

    def forward(self, points, embedding, obj_index):
        g = self.feat(points.transpose(1, 2), embedding)[:, :, None]  # [B, F, 1]
        r = run_head(self.head_r, g.squeeze(2)).unsqueeze(2)
        t = run_head(self.head_t, g.squeeze(2)).unsqueeze(2)
        rotation = normalise_quaternion(select_class(r, obj_index, 4).squeeze(1))
        return rotation, select_class(t, obj_index, 3).squeeze(1)


class DenseFusion(nn.Module):
    """The estimator, plus the refiner for the `iterative` variant."""

    def __init__(self, cfg: ModelConfig, num_objects: int):
        super().__init__()
        self.variant = cfg.variant
        self.estimator = PoseEstimator(cfg, num_objects)
        self.refiner = PoseRefiner(cfg, num_objects) if cfg.variant == "iterative" else None


# ---------------------------------------------------------------- segmentation
def conv_block(cin: int, cout: int, stride: int = 1) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, stride, 1, bias=False),
        nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True),
        nn.Conv2d(cout, cout, 3, 1, 1, bias=False),
        nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True),
    )


class Segmentation(nn.Module):
    """Encoder–decoder (U-Net): rgb [B, 3, h, w] → logits [B, K+1, h, w], class 0 background.
    h and w must be divisible by 2^(len(widths) − 1)."""

    def __init__(self, cfg: SegmentationConfig, num_objects: int):
        super().__init__()
        w = cfg.widths
        pairs = list(zip(w[:-1], w[1:], strict=True))
        self.down = nn.ModuleList([conv_block(3, w[0])] + [conv_block(a, b, 2) for a, b in pairs])
        self.up = nn.ModuleList(conv_block(b + a, a) for a, b in pairs)
        self.classifier = nn.Conv2d(w[0], num_objects + 1, 1)

    def forward(self, rgb):
        skips, x = [], rgb
        for block in self.down:
            x = block(x)
            skips.append(x)
        for block, skip in zip(reversed(self.up), reversed(skips[:-1]), strict=True):
            x = F.interpolate(x, size=skip.shape[2:], mode="bilinear", align_corners=False)
            x = block(torch.cat([x, skip], 1))
        return self.classifier(x)
