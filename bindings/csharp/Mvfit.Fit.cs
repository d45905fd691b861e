// Mvfit.Fit.cs - fitting the body model (mvfit/fit.h).
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class FitterHandle : MvfitHandle
    {
        public FitterHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_fitter_free(handle); return true; }
    }

    internal sealed class FitResultHandle : MvfitHandle
    {
        public FitResultHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_fit_result_free(handle); return true; }
    }

    /// <summary>C struct mvfit_fitter_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeFitterOptions
    {
        public uint version;
        public int num_betas, use_boc, use_confidence, robust_triangulation, warm_start,
                   shape_frames, limited_memory, print_level;
    }

    /// <summary>Creation-time options; a new instance holds the library's defaults.</summary>
    public sealed class FitterOptions
    {
        public int NumBetas;
        public bool UseBoc, UseConfidence, RobustTriangulation, WarmStart, LimitedMemory;
        public int ShapeFrames, PrintLevel;

        public FitterOptions()
        {
            var o = new NativeFitterOptions();
            Native.Check(Native.mvfit_fitter_options_init(ref o, 1));
            NumBetas = o.num_betas; UseBoc = o.use_boc != 0; UseConfidence = o.use_confidence != 0;
            RobustTriangulation = o.robust_triangulation != 0; WarmStart = o.warm_start != 0;
            ShapeFrames = o.shape_frames; LimitedMemory = o.limited_memory != 0; PrintLevel = o.print_level;
        }

        internal NativeFitterOptions ToNative()
        {
            return new NativeFitterOptions
            {
                version = 1, num_betas = NumBetas, use_boc = UseBoc ? 1 : 0, use_confidence = UseConfidence ? 1 : 0,
                robust_triangulation = RobustTriangulation ? 1 : 0, warm_start = WarmStart ? 1 : 0,
                shape_frames = ShapeFrames, limited_memory = LimitedMemory ? 1 : 0, print_level = PrintLevel,
            };
        }
    }

    /// <summary>mvfit_fit_param, pinned numbers (see fit.h / docs/fitting.md).</summary>
    public enum FitParam : int
    {
        Stage1PosePrior = 0, Stage1Bone = 1, Stage2PosePrior = 2, Stage2Shape = 3, Stage2Keypoints = 4,
        TemporalPose = 5, TemporalTrans = 6, ShapeBound = 7, Tol = 8, AcceptableTol = 9, AcceptableIter = 10,
        MaxIterStage1 = 11, MaxIterStage2 = 12, MaxCpuTime = 13, MinConfidence = 14, RobustThresholdPx = 15,
        UseBoc = 16, UseConfidence = 17, RobustTriangulation = 18, WarmStart = 19, BocWhenWarm = 20,
        ShapeFrames = 21, LimitedMemory = 22, PrintLevel = 23,
        AcceptableObjChange = 24, WarmMultipliers = 25, WarmMuInit = 26, PresolveIter = 27, PresolveTol = 28,
        Stage2Reprojection = 29, ReprojectionSigmaPx = 30,
        Face = 31, FaceExpressions = 32, FaceExpressionPrior = 33, FaceEyes = 34,
        ExpReuseSolver = 1000, ExpDenseSolver = 1001, ExpPresolveCertify = 1002,
    }

    /// <summary>C struct mvfit_fit_terms.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct FitTerms
    {
        public double PosePrior, Bone, Shape, Keypoints, Temporal;
    }

#pragma warning disable 0169, 0649  // fields written by the marshaller
    /// <summary>C struct mvfit_fit_stage_info (80 bytes).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct StageInfo
    {
        public int Ran;
        /// <summary>Ipopt's ApplicationReturnStatus (0 succeeded, 1 acceptable, -1 max iter...).</summary>
        public int Status;
        public int Iterations;
        /// <summary>Iterations of the LM pre-solve before Ipopt (0: none).</summary>
        public int PresolveIterations;
        public double Seconds;
        public double Objective;
        public FitTerms Terms;
        IntPtr statusName;

        /// <summary>"Solve_Succeeded", ... (valid while the result lives).</summary>
        public string StatusName { get { return Native.Utf8(statusName); } }
    }
#pragma warning restore 0169, 0649

    /// <summary>C struct mvfit_fit_summary (200 bytes).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct FitSummary
    {
        /// <summary>Metres: mean |fitted - target| over the keypoints used.</summary>
        public double Mpjpe;
        public int KeypointsUsed;
        public int NumBetas;
        public int Warm;
        public int ShapeHeld;
        public double TriangulationSeconds;
        public double TotalSeconds;
        public StageInfo Stage1;
        public StageInfo Stage2;
    }

    /// <summary>A fit's result (independent of the fitter).</summary>
    public sealed partial class FitResult : IDisposable
    {
        readonly FitResultHandle handle;

        internal FitResult(FitResultHandle h) { handle = h; }
        internal FitResultHandle Handle { get { return handle; } }

        public void Dispose() { handle.Dispose(); }

        /// <summary>Shape, SMPL's 72 pose values and translation: SMPL's 24 joints
        /// only (the library's BufferSize error otherwise): ModelParams() for any model.</summary>
        public BodyParams Params
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_fit_result_params(handle, null, UIntPtr.Zero, out n, null, null));
                var p = new BodyParams { Betas = new double[(int)n.ToUInt64()] };
                Native.Check(Native.mvfit_fit_result_params(handle, p.Betas, n, out n, p.Pose, p.Trans));
                return p;
            }
        }

        /// <summary>The fitted pose of a model of any skeleton: J x 3 axis-angle values,
        /// row-major in the model's joint order (Params holds SMPL's 24 only).</summary>
        public double[] Pose()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_fit_result_pose(null, UIntPtr.Zero, out n, handle));
            var p = new double[3 * (int)n.ToUInt64()];
            Native.Check(Native.mvfit_fit_result_pose(p, n, out n, handle));
            return p;
        }

        /// <summary>The fitted expression coefficients (SMPL-X's psi): the fitter's
        /// FaceExpressions values capped at the model's count, zeros when the face stage
        /// did not run; empty for a model without expressions.</summary>
        public double[] Expression()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_fit_result_expression(null, UIntPtr.Zero, out n, handle));
            var e = new double[(int)n.ToUInt64()];
            Native.Check(Native.mvfit_fit_result_expression(e, n, out n, handle));
            return e;
        }

        public FitSummary Summary
        {
            get
            {
                var s = new FitSummary();
                Native.Check(Native.mvfit_fit_result_summary(out s, handle));
                return s;
            }
        }

        /// <summary>Shape, pose (the model's 3J values, as Pose()) and translation of a
        /// model of any skeleton, as Model.Forward takes them.</summary>
        public BodyParams ModelParams()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_fit_result_params(handle, null, UIntPtr.Zero, out n, null, null));
            var p = new BodyParams { Betas = new double[(int)n.ToUInt64()], Pose = Pose() };
            Native.Check(Native.mvfit_fit_result_params(handle, p.Betas, n, out n, null, p.Trans));
            return p;
        }

        /// <summary>EasyMocap's Rh, Th and poses (with poses[0..2] = 0): SMPL's 24
        /// joints only (the library's BufferSize error otherwise); for other
        /// skeletons take Pose() with its first three values zeroed.</summary>
        public void EasyMocap(out double[] rh, out double[] th, out double[] poses)
        {
            rh = new double[3]; th = new double[3]; poses = new double[72];
            Native.Check(Native.mvfit_fit_result_easymocap(handle, rh, th, poses));
        }

        /// <summary>The J posed joints, [J][3] flattened (72 values for SMPL).</summary>
        public double[] Joints()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_fit_result_pose(null, UIntPtr.Zero, out n, handle));
            var j = new double[3 * (int)n.ToUInt64()];
            Native.Check(Native.mvfit_fit_result_joints(handle, j, new UIntPtr((uint)j.Length)));
            return j;
        }

        /// <summary>Fitted layout keypoints [K][3] (NaN rows: unattached).</summary>
        public double[] Keypoints()
        {
            UIntPtr n;
            int rc = Native.mvfit_fit_result_keypoints(handle, null, UIntPtr.Zero, out n);
            if (rc != (int)ErrorCode.BufferSize) Native.Check(rc);
            var k = new double[3 * (int)n.ToUInt64()];
            Native.Check(Native.mvfit_fit_result_keypoints(handle, k, new UIntPtr((uint)k.Length), out n));
            return k;
        }

        /// <summary>The posed mesh [N][3] (computed on request).</summary>
        public double[] Vertices()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_fit_result_vertices(handle, null, UIntPtr.Zero, out n));
            var v = new double[3 * (int)n.ToUInt64()];
            Native.Check(Native.mvfit_fit_result_vertices(handle, v, new UIntPtr((uint)v.Length), out n));
            return v;
        }
    }

    /// <summary>A fitter: one model, one layout, a sequence's state. One thread at a time.</summary>
    public sealed class Fitter : IDisposable
    {
        readonly FitterHandle handle;
        readonly Model model;  // the C fitter keeps the model alive too; this keeps the wrapper

        public Fitter(Model model, FitterOptions options = null)
        {
            if (model == null) throw new ArgumentNullException("model");
            this.model = model;
            var o = (options ?? new FitterOptions()).ToNative();
            Native.Check(Native.mvfit_fitter_new(out handle, model.Handle, ref o));
        }

        public void Dispose() { handle.Dispose(); }

        internal FitterHandle Handle { get { return handle; } }

        public Model Model { get { return model; } }

        public void SetLayout(Layout layout)
        {
            Native.Check(Native.mvfit_fitter_set_layout(handle, layout.Handle));
        }

        public int NumKeypoints
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_fitter_num_keypoints(out n, handle));
                return (int)n.ToUInt64();
            }
        }

        public void SetParam(FitParam p, double value) { Native.Check(Native.mvfit_fitter_set_param(handle, (int)p, value)); }

        public double GetParam(FitParam p)
        {
            double v;
            Native.Check(Native.mvfit_fitter_get_param(out v, handle, (int)p));
            return v;
        }

        public static void ParamBounds(FitParam p, out double lower, out double upper)
        {
            Native.Check(Native.mvfit_fitter_param_bounds(out lower, out upper, (int)p));
        }

        /// <summary>Loads an SMPLify GMM pose prior (.npz); null restores the default (learned from CMU motion capture).</summary>
        public void LoadPosePrior(string path)
        {
            Native.Check(Native.mvfit_fitter_load_pose_prior(handle, path == null ? null : Native.Utf8z(path)));
        }

        public void Reset() { Native.Check(Native.mvfit_fitter_reset(handle)); }

        static FitResult Finish(int rc, FitResultHandle h)
        {
            if (rc != 0)
            {
                MvfitException e = Native.LastError(rc);
                h.Dispose();  // a result produced with MVFIT_ESOLVER is still ours to free
                throw e;
            }
            return new FitResult(h);
        }

        /// <summary>Fits one frame: keypoints [view][keypoint][x, y, confidence] flattened, pixels.</summary>
        public FitResult Fit2D(Rig rig, double[] keypoints, int numViews)
        {
            int k = Triangulation.KeypointsPerView(keypoints, numViews);
            FitResultHandle h;
            int rc = Native.mvfit_fitter_fit_2d(out h, handle, rig.Handle, keypoints,
                                                new UIntPtr((uint)numViews), new UIntPtr((uint)k));
            return Finish(rc, h);
        }

        /// <summary>Fits 3D keypoints [K][3] (metres); confidences (K, &lt;= 0 missing) or null.</summary>
        public FitResult Fit3D(double[] keypoints, double[] confidences = null)
        {
            if (keypoints == null || keypoints.Length % 3 != 0) throw new ArgumentException("keypoints must hold [K][3] values");
            int k = keypoints.Length / 3;
            if (confidences != null && confidences.Length != k)
                throw new MvfitException(ErrorCode.Shape, "confidences has " + confidences.Length + " values, expected " + k);
            FitResultHandle h;
            int rc = Native.mvfit_fitter_fit_3d(out h, handle, keypoints, confidences, new UIntPtr((uint)k));
            return Finish(rc, h);
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_fitter_options_init(ref NativeFitterOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_fitter_new(out FitterHandle f, ModelHandle model, ref NativeFitterOptions o);
        [DllImport(Lib)] internal static extern void mvfit_fitter_free(IntPtr f);
        [DllImport(Lib)] internal static extern int mvfit_fitter_set_param(FitterHandle f, int param, double value);
        [DllImport(Lib)] internal static extern int mvfit_fitter_get_param(out double v, FitterHandle f, int param);
        [DllImport(Lib)] internal static extern int mvfit_fitter_param_bounds(out double lo, out double hi, int param);
        [DllImport(Lib)] internal static extern int mvfit_fitter_set_layout(FitterHandle f, LayoutHandle layout);
        [DllImport(Lib)] internal static extern int mvfit_fitter_num_keypoints(out UIntPtr n, FitterHandle f);
        [DllImport(Lib)] internal static extern int mvfit_fitter_load_pose_prior(FitterHandle f, byte[] path);
        [DllImport(Lib)] internal static extern int mvfit_fitter_reset(FitterHandle f);
        [DllImport(Lib)] internal static extern int mvfit_fitter_fit_2d(out FitResultHandle r, FitterHandle f, RigHandle rig,
            double[] keypoints, UIntPtr numViews, UIntPtr numKeypoints);
        [DllImport(Lib)] internal static extern int mvfit_fitter_fit_3d(out FitResultHandle r, FitterHandle f,
            double[] keypoints, double[] confidences, UIntPtr numKeypoints);
        [DllImport(Lib)] internal static extern void mvfit_fit_result_free(IntPtr r);
        [DllImport(Lib)] internal static extern int mvfit_fit_result_params(FitResultHandle r, [Out] double[] betas,
            UIntPtr capacity, out UIntPtr numBetas, [Out] double[] pose, [Out] double[] trans);
        [DllImport(Lib)] internal static extern int mvfit_fit_result_pose([Out] double[] pose, UIntPtr capacity,
            out UIntPtr count, FitResultHandle r);
        [DllImport(Lib)] internal static extern int mvfit_fit_result_expression([Out] double[] expression,
            UIntPtr capacity, out UIntPtr count, FitResultHandle r);
        [DllImport(Lib)] internal static extern int mvfit_fit_result_easymocap(FitResultHandle r, [Out] double[] rh,
            [Out] double[] th, [Out] double[] poses);
        [DllImport(Lib)] internal static extern int mvfit_fit_result_summary(out FitSummary s, FitResultHandle r);
        [DllImport(Lib)] internal static extern int mvfit_fit_result_keypoints(FitResultHandle r, [Out] double[] o,
            UIntPtr capacity, out UIntPtr count);
        [DllImport(Lib)] internal static extern int mvfit_fit_result_joints(FitResultHandle r, [Out] double[] o, UIntPtr capacity);
        [DllImport(Lib)] internal static extern int mvfit_fit_result_vertices(FitResultHandle r, [Out] double[] o,
            UIntPtr capacity, out UIntPtr count);
    }
}
