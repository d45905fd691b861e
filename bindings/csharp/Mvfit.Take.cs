// Mvfit.Take.cs - whole-take refinement after the per-frame fits (mvfit/take.h).
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class TakeHandle : MvfitHandle
    {
        public TakeHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_take_free(handle); return true; }
    }

    /// <summary>C struct mvfit_take_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeTakeOptions
    {
        public uint version;
        public int refine_shape;
        public double fps;
        public uint threads;
        public uint reserved_;
    }

    /// <summary>C struct mvfit_take_summary (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct TakeSummary
    {
        public uint Version;
        public int Iterations, Factorizations, Converged, Reserved;
        public double ObjectiveBefore, ObjectiveAfter, Seconds, FactorSeconds, EvalSeconds;
    }

    /// <summary>mvfit_take_param, pinned numbers (take.h).</summary>
    public enum TakeParam : int
    {
        PosePrior = 0, Shape = 1, Keypoints = 2, KeypointSigmaMm = 3, Reprojection = 4, ReprojectionSigmaPx = 5,
        PoseVelocity = 6, PoseAcceleration = 7, TransVelocity = 8, TransAcceleration = 9, ShapeBound = 10,
        MaxIter = 11, Tol = 12, IrlsRounds = 13,
        LearnOffsets = 14, OffsetSigmaMm = 15, OffsetBoundMm = 16,
        CutSpeed = 17, CutTurn = 18,   // m/s, rad/s: faster root moves are cuts (no smoothing across; 0: never)
        KeypointsWith2d = 19,          // the 3D term's factor for a keypoint seen in the 2D term (default 0.3)
    }

    public sealed class TakeOptions
    {
        /// <summary>One shape estimated over the take (else the per-frame fits' mean).</summary>
        public bool RefineShape = true;
        /// <summary>The take's frame rate (the smoothness terms are in physical units).</summary>
        public double Fps = 30.0;
        /// <summary>Worker threads (0: the hardware's, at most 8).</summary>
        public uint Threads = 0;

        internal NativeTakeOptions ToNative()
        {
            var o = new NativeTakeOptions();
            Native.Check(Native.mvfit_take_options_init(ref o, 1));
            o.refine_shape = RefineShape ? 1 : 0;
            o.fps = Fps;
            o.threads = Threads;
            return o;
        }
    }

    /// <summary>One person's frames, refined together: one shape, smooth motion,
    /// robust 3D and 2D data, gaps filled. One thread at a time.</summary>
    public sealed class Take : IDisposable
    {
        readonly TakeHandle handle;

        /// <summary>A take for the fitter's model, layout, prior and shape size; rig: the
        /// cameras of the 2D keypoints given to AddFrame, or null (3D data only).</summary>
        public Take(Fitter fitter, Rig rig, TakeOptions options = null)
        {
            if (fitter == null) throw new ArgumentNullException("fitter");
            var o = (options ?? new TakeOptions()).ToNative();
            Native.Check(rig == null ? Native.mvfit_take_new_norig(out handle, fitter.Handle, IntPtr.Zero, ref o)
                                     : Native.mvfit_take_new(out handle, fitter.Handle, rig.Handle, ref o));
        }

        public void Dispose() { handle.Dispose(); }

        /// <summary>Appends the next frame: its per-frame result (null: a gap) and its 2D
        /// detections [view][keypoint][x, y, c] flattened (null: none).</summary>
        public void AddFrame(FitResult fit, double[] keypoints, int numViews)
        {
            int k = keypoints == null ? 0 : Triangulation.KeypointsPerView(keypoints, numViews);
            var v = new UIntPtr(keypoints == null ? 0u : (uint)numViews);
            Native.Check(fit == null ? Native.mvfit_take_add_gap(handle, IntPtr.Zero, keypoints, v, new UIntPtr((uint)k))
                                     : Native.mvfit_take_add_frame(handle, fit.Handle, keypoints, v, new UIntPtr((uint)k)));
        }

        /// <summary>The frames held: [first, end).</summary>
        public void Frames(out long first, out long end)
        {
            UIntPtr f, e;
            Native.Check(Native.mvfit_take_frames(out f, out e, handle));
            first = (long)f.ToUInt64();
            end = (long)e.ToUInt64();
        }

        /// <summary>Refines frames [first, first + count) together.</summary>
        public TakeSummary Refine(long first, long count)
        {
            var s = new TakeSummary { Version = 1 };
            Native.Check(Native.mvfit_take_refine(ref s, handle, new UIntPtr((ulong)first), new UIntPtr((ulong)count)));
            return s;
        }

        public void HoldShape() { Native.Check(Native.mvfit_take_hold_shape(handle)); }

        public double[] Betas()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_take_betas(null, UIntPtr.Zero, out n, handle));
            var b = new double[(int)n.ToUInt64()];
            Native.Check(Native.mvfit_take_betas(b, n, out n, handle));
            return b;
        }

        /// <summary>Each layout keypoint's offset in use, K x 3 row-major (metres, in its
        /// frame joint's axes; NaN rows for keypoints without one): the layout's, or the
        /// learned one with TakeParam.LearnOffsets after a refinement.</summary>
        public double[] KeypointOffsets()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_take_keypoint_offsets(null, UIntPtr.Zero, out n, handle));
            var o = new double[3 * (int)n.ToUInt64()];
            Native.Check(Native.mvfit_take_keypoint_offsets(o, n, out n, handle));
            return o;
        }

        /// <summary>Frame `frame`'s current estimate as an ordinary fit result.</summary>
        public FitResult Result(long frame)
        {
            FitResultHandle h;
            Native.Check(Native.mvfit_take_result(out h, handle, new UIntPtr((ulong)frame)));
            return new FitResult(h);
        }

        public void Release(long before) { Native.Check(Native.mvfit_take_release(handle, new UIntPtr((ulong)before))); }

        public void SetParam(TakeParam p, double value) { Native.Check(Native.mvfit_take_set_param(handle, (int)p, value)); }

        public double GetParam(TakeParam p)
        {
            double v;
            Native.Check(Native.mvfit_take_get_param(out v, handle, (int)p));
            return v;
        }

        public static void ParamBounds(TakeParam p, out double lower, out double upper)
        {
            Native.Check(Native.mvfit_take_param_bounds(out lower, out upper, (int)p));
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_take_options_init(ref NativeTakeOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_take_new(out TakeHandle t, FitterHandle f, RigHandle rig, ref NativeTakeOptions o);
        [DllImport(Lib, EntryPoint = "mvfit_take_new")]
        internal static extern int mvfit_take_new_norig(out TakeHandle t, FitterHandle f, IntPtr rig, ref NativeTakeOptions o);
        [DllImport(Lib)] internal static extern void mvfit_take_free(IntPtr t);
        [DllImport(Lib)] internal static extern int mvfit_take_add_frame(TakeHandle t, FitResultHandle fit, double[] keypoints,
            UIntPtr numViews, UIntPtr numKeypoints);
        [DllImport(Lib, EntryPoint = "mvfit_take_add_frame")]
        internal static extern int mvfit_take_add_gap(TakeHandle t, IntPtr fit, double[] keypoints, UIntPtr numViews,
            UIntPtr numKeypoints);
        [DllImport(Lib)] internal static extern int mvfit_take_frames(out UIntPtr first, out UIntPtr end, TakeHandle t);
        [DllImport(Lib)] internal static extern int mvfit_take_refine(ref TakeSummary s, TakeHandle t, UIntPtr first, UIntPtr count);
        [DllImport(Lib)] internal static extern int mvfit_take_hold_shape(TakeHandle t);
        [DllImport(Lib)] internal static extern int mvfit_take_betas([Out] double[] b, UIntPtr capacity, out UIntPtr count, TakeHandle t);
        [DllImport(Lib)] internal static extern int mvfit_take_keypoint_offsets([Out] double[] o, UIntPtr capacity, out UIntPtr count, TakeHandle t);
        [DllImport(Lib)] internal static extern int mvfit_take_result(out FitResultHandle r, TakeHandle t, UIntPtr frame);
        [DllImport(Lib)] internal static extern int mvfit_take_release(TakeHandle t, UIntPtr before);
        [DllImport(Lib)] internal static extern int mvfit_take_set_param(TakeHandle t, int param, double value);
        [DllImport(Lib)] internal static extern int mvfit_take_get_param(out double v, TakeHandle t, int param);
        [DllImport(Lib)] internal static extern int mvfit_take_param_bounds(out double lo, out double hi, int param);
    }
}
