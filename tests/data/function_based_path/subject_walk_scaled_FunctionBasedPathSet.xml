<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
	<Set_FunctionBasedPath_>
		<objects>
			<FunctionBasedPath name="/forceset/addbrev_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.14245710812942461 -0.0047546446324692564 -0.0050550867417694595 0 0 0 -0.05786406957751114 -0.002683280984470971 0 0 0 -0.0093171091698038746 0 0 0 0.0062112037080099573 0 0 0 0 0 -0.035522013190695319 0 0 0 0 -0.02025745655973632 0 0 0 0.0041468892378419631 0 0 0 0 0 0.0017667387967960047 0 0 0 0 0 0 0 0 0 0.0072938660752282867 0.0059833899103329995 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addlong_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.24000048398273363 -0.005041852456555391 0 0 0 0 -0.062601586737513551 0 0 0 0 -0.0034843052634738999 0 0 0 0.010933317605896322 0 0 0 0 0 -0.054127177562792131 0 0 0 0 -0.015873630403530414 0 0 0 0.02055469817698112 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.010332267949657463 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addmagDist_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.21173909063676177 0 -0.0021318470334681446 0 0 0 -0.054043752749131944 0 0 0 0 0.024058234225509515 0 0 0 0.014020775999281899 0 0 0 0 0 0.027558262102260204 0.003815861087464859 0 0 0 0.0063779159383729892 0 0 0 -0.017534710680431227 0 0 0 0 0 0.030272066014911777 0 0 0 0.0089909153606606632 0 0 0 0 -0.0078352086964012316 -0.0097875872550559125 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addmagIsch_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.32353294561367418 -0.0051025855319442488 0.0019962554763348389 0 0 0 -0.037747928079156286 0 0 0 0 0.032548914066789898 0 0 0 0.009590880026632255 0 0 0 0 0 0.046137088365698867 -0.0047901072134942553 0 0 0 0 0 0 0 -0.029175269891423852 0 0 0 0 0 0.02820017174329412 0 0 0 0 0 0 0 0 0 -0.011850443780646971 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addmagMid_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.13877948391021208 0 -0.0041350026223996323 0 0 0 -0.070360676207779443 0 0 0 0 0.0052626880359684502 0 0 0 0.013720126037286605 0 0 0 0 0 -0.0049183849499582349 0.0073190041122030538 0 0 0 -0.0038829787623549349 0 0 0 0 0 0 0 0 0 0.026036050303147564 0 0 0 0.017497837287123476 0 0 0 0 -0.0018957943476299523 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addmagProx_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.12161364405877585 0.0054554913010646539 -0.0077519471947840131 0 0 0 -0.052868361574194424 -0.003055550428242286 0 0 0 -0.0094825218783050735 -0.0057190053844426081 0 0 0.0051729108701961159 0 0 0 0 0 -0.024847317254928097 0.0073828086676200203 0 0 0 -0.017260145369685037 0 0 0 0 0 0 0 0 0 0.0053947463138846784 0 0 0 0 0 0 0 0 0 0.0055850491890493716 0 0 0 0 0 0 0 0.0095425867947502418 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/bflh_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r /jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.41462117626218109 -0.032983428108692286 0 -0.00058721273928876501 0 0 0.0074567598165651682 0.0011593743287556123 0 0 0 0.0025241971503742544 0 0 0 0 0 0 0 0 0 -0.026880739775491949 0 0 0 0 -0.0046203837768163366 0 0 0 0 0 0 0 0 0 0.022331379146980638 0 0 0 0 0 0 0 0 0 0.0051263452246442451 0 0 0 0 0 0 0 0 0 0.056371068789418409 -0.00098585156311452749 0 0 0 0.0030351478208665642 0 0 0 0 0 0 0 0 0 0.0091662097851941439 0 0 0 0.0072464832408443789 0 0 0 0 0 -0.032637509976500861 0 0 0 0 0 0 0 0 0 0.023095053317070555 0 0 0 -0.0031774020005446539 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.012162928157903638 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/bfsh_r">
				<coordinate_paths>/jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.23029536653653834 -0.023431986132078288 0 -0.0014789591210556138 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/edl_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.51247372781506784 -0.03927000235435555 -0.0047611829762018148 0 0 0.0041876919835518844</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/ehl_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.4755008806115314 -0.0425930781422151 -0.0057178770519446852 0.0028530748965417707 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/fdl_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.5008467676701972 0.011328268108030618 -0.0076418436937205599 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/fhl_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.47701369891816037 0.017960833217906778 -0.0080673380364880715 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/gaslat_r">
				<coordinate_paths>/jointset/walker_knee_r/knee_angle_r /jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.52895590471700882 0.053671625155737479 -0.0097276535258982635 -0.0077812672230918121 0.0017334514454033338 -4.8844743205234621e-05 -0.027737078465697194 -0.00018678726487193143 0.0007752692357663242 0.00041244513915279134 -0.00057688735318618288 0.01294818205669507 -0.00098946057502732757 -0.00017082008761418039 -0.00026348047900544188 -0.014135626385776132 0.0014001881346805689 -2.3320132275613237e-05 0.0054946248988185153 -0.00045970056691348442 -0.00071809269806485899</coefficients>
						<dimension>2</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/gasmed_r">
				<coordinate_paths>/jointset/walker_knee_r/knee_angle_r /jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.53658574611048515 0.053219098135943575 -0.0075514519135435974 -0.0074451846936423446 0 0 -0.012532516394854349 0 0 0 0 -0.0079830337434131961 0 0 0 0 0 0 0.00070748058827054851 0 0</coefficients>
						<dimension>2</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmax1_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.20800021308377803 0.023111301327058586 0.017362756087270604 -0.0049589783734467676 -0.00086034659159888187 0.0026089134214451371 0.019733586231502582 0.021020843938244379 -0.018483290901260274 0.0068037183407369268 0.017000121640037728 -0.0091830806351553187 0.0029384632826487877 -0.0049198913044415449 -0.014448318857854239 -0.0019469779757014341 0.0058891053498894529 0.011506707067954843 0.00042203193935873756 0.0034233108204331014 0.001453449087183493 0.051696356288760022 -0.031957580828960955 -0.0086633257899452719 0.020424693346221157 0.0035334901746898483 0.019446535141215939 0.029267643058343576 -0.0071457566389233522 -0.0064557316062099548 -0.0057946926793256545 0.0079384031653391696 0.0012270262355511684 -0.00083014568889622188 -0.0018559478160989245 0.0055013293206520502 -0.0024374172489326331 0.0070042397747405597 -0.0035490632704975335 -0.009038235345609321 -0.0066108914532906713 -0.010341835792362888 -0.0030475832632213644 0.0099274781171971981 0.0022045832587174251 0.0029826822801743507 -0.00028706986186255809 0.0012045704919432202 -0.0083284812164471748 0.0061568157897847614 0.01039344556549506 -0.0075139141157286333 0.0046840126185871698 -0.0021494873134333473 -0.0082070443932812202 -0.0045086627474586758</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmax2_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.23282405501991946 0.02422350170152061 0.022799099120784701 -0.012721339756031234 -0.0045605109644625708 0.0028061131117292381 0.0081273930224522468 0.0038588897137608251 0.0050457214590071088 0.0028136410268258714 -0.0051923622398185963 -0.0029631159207591036 -0.011981211498036028 -0.0025329949371159766 0.023321446967487849 0.00673652838355968 0.0050310363617349467 -0.029395393224679458 -0.0012399403745337826 0.022374929740197228 -0.0068888584124807686 0.066039316396225456 -0.023753446822279162 -0.012184697340896798 0.014016929546344297 0.01125240761919599 0.02176952925995005 0.031117694416311445 -0.011864281965247437 -0.014582062025124933 -0.016317995591319374 -0.0036628488730517847 -0.0072903251355708465 0.003734318667586679 0.0082655990334790132 -0.0038632348141862658 -0.0071748378108414876 0.0050321746759586046 0.00042618981152966952 -0.013448229442177231 -0.011157490560709186 -0.023130258955431835 0.01555646668844261 0.022018872044553852 0.002603513426562707 -0.0035288338673366546 -0.002515654839803096 -0.0022889240865203429 -0.004491744314832063 0.0089453276327753316 0.015356988347521802 -0.012895345836473929 0.0041964528999112929 0.00054909661823389203 -0.0045851542714778135 -0.0027525894946531198</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmax3_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.23035134736070126 0.021022370490260931 0.0095444336152708774 -0.0039863134579286846 0 0 -0.051035196804543465 -0.0067121964254591628 0.0090262865530209048 0 0 0.016898540698839528 -0.014001901091070201 0 0 0.019119286200080462 0 0 0.0062237156544892661 0 0 0.08257588720785064 -0.013253492982785968 0 0 0 0.056539113929941119 0.015624860519596065 -0.014361838062761307 0 -0.036430098431841515 0.03431526424138142 0 -0.051830656404259802 0 -0.01420393273571861 0.0076320363835420523 0.0048961728330170623 -0.005564186220229729 0 -0.040523650377279528 0 0 -0.014715596336458381 -0.026208739358407493 0.042370557273942885 -0.019479452266834868 0 0 0.013819766979068468 0 0.029017752756633323 0.01431090799167967 0 0 -0.0083253076355075204</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmed1_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.13927220701400114 -0.0075656405083102361 0.007514683929179926 0 0 0 0.057569564713961581 0.01531687628563543 -0.024767998370021291 0 0 -0.0090331951682487577 -0.0043034497655170386 0 0 -0.0058253127780609204 0 0 0 0 0 0.011337222222721348 -0.050815259163860212 -0.012421042811821792 0 0 -0.0087149632208003251 0.018144671805857819 0.012218131961900563 -0.01467397366739479 0.0041558370774561794 0 0 0 0 0 -0.0089170858581552846 0 0 0.016959383753874978 -0.019681204202073654 -0.014872269160757807 0.0065847172878523638 0.0081165184672442135 0 0 0 0.0074987606988576446 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmed2_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.16969136744765007 0.010376126592440591 0.0034577967680556594 0 0 0 0.052433796390816037 0.017037475126287466 -0.025334582624715378 0 0 -0.010426409581722352 -0.00544220960180838 0 0 -0.0051612879983563634 0 0 0 0 0 0.021806740955393509 -0.052521365887195526 -0.0053215966321306946 0.0076488512890381779 0 0.0048328666099760635 0.014064556932705972 0 0 0 0 0 0 0 0 -0.0045850368674619632 0.0034592299367541316 0 0 -0.023946803620076295 -0.010325908702929806 0.020713988315031236 0.0057681011981266569 0 0 0 0 -0.015465539460418495 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmed3_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.13223391975261789 0.024357916694245023 0.00094816046193449204 -0.0040783693292894578 0 0 0.043427581803597931 0.018159995421879949 -0.024217484609517715 0 0 -0.011046272483270815 -0.0066723664131731518 0 -0.0043651508520364951 -0.0035004570119371711 0 0 0 0 0 0.027485889078994314 -0.047996644299127582 0 0.012489541554512198 0 0.01139301462680713 0.01909353102541423 0 0 0 0 0 0 0 0 0 0 0 0 -0.022668839008157075 0 0.023080755661319619 0.0047138268640287348 0 0 -0.0023197825443639071 0 -0.018621532160807149 0 -0.015518607348629655 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmin1_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.10725722875217469 -0.014631740610538955 0.011409533318293792 0.0035277629770720017 0 0 0.054654057309273696 0.0026978395733955542 -0.02590109548460608 0 0 -0.0063738680683540425 -0.0041519642374455391 0 0 -0.0062640768629901597 0 0 0 0 0 -0.0084967310811341866 -0.048720981691071648 0 0.012318582236666306 0 -0.012253022591463544 0.019470977459994005 0 -0.02057507825122349 0.0081083198859497312 0 0 0 0 0 -0.0047783152841349274 0.0058043296125171564 -0.010187902147715536 0 -0.02249380549686518 0 0.034669077282648592 0.0083919622346814108 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmin2_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.11292081088304633 0.0034884825522070229 0.006234413131565553 0 0 0 0.050639496420411004 -0.0048302784272550876 -0.026341090162780217 0 0 -0.0069040887991579552 0 0 0 -0.0053498024988721882 0 0 0 0 0 -0.0031360507481891053 -0.045887297695554781 0 0 0 0.0039927500835670047 0.017458205624933606 0 0 0 -0.010625326445879071 0 0 0 0 -0.0032634354026308929 0 0 0.01583177452981744 -0.023305291432432925 0 0.019973382613505664 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmin3_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.090997018222171752 0.014695712492509283 0 0 0.0019257866334748417 0 0.042157558138148608 -0.0028733974385947206 -0.020933587388064036 0 0 -0.0089248173652809303 0 0.006228173728637933 0 -0.0030240201863731657 0 0 0 0 0 0.0035271687277628975 -0.04198924233230493 0 0 0 0.012823923556190541 0.017441340131201015 0 0 0 -0.0079265864819635223 0 0 0 0 0 0 0 0 -0.020502174632398552 0 0 0 0 0 0 0 -0.0085620291557830294 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/grac_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r /jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.4359465871307629 -0.02644192237327047 -0.0097719194494019883 0 0 0.00037947576743962318 0.004992784094351427 0.0034582646833191521 0 0 0 0.0029368206999555078 0 0 0 0 0 0 0 0 0 -0.059746228404710805 0 0 0 0 -0.0037162982791996814 0 0 0 0 0 0 0 0 0 0.030361770317547807 0 0 0 0 0 0 0 0 0 0.013949912166956631 0 0 0 0 0 0 0 0 0 -0.015316279250612297 -0.0034208616954690212 0 0 0 -0.0059379775110506823 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.00627549277314379 0 0 0 0 0 0 0 0 0 0.031937554341249959 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.016795065067401499 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/iliacus_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.22704896699042407 -0.010716228208709036 4.6284388436927479e-05 0.0017777209772871065 0.00037168847622496258 -7.7637092975791158e-05 0.006532888574156734 -0.0020925550809294275 -0.0005504231999316 0.00034979505714778913 0.00077050551244785314 0.0018156679217743647 -0.00427562357424505 -0.0029831370188786012 0.0014281929490403077 0.0057471021936213113 0.0098206437779416247 -0.0040831688659022942 -0.0058274904576575103 0.0099075905967855368 -0.0089834315178561452 -0.038975101609623398 8.0014226801775314e-05 -0.0023640350617168712 -0.00042764956012385338 -0.00095550846346987922 -0.017850731221366781 -0.0012838418025560069 0.0029564553410952135 0.0018405349599502656 0.0042931211313473423 -0.0080655142658042737 0.0052193791794908559 0.017539902201519787 -0.020396574061234476 0.021654676439210627 0.0005748842728904778 -0.0014299033362430694 0.0033030218995144319 -0.00042930031778159517 2.2279694067085016e-05 -0.0036602158979767785 0.0043545208750416543 -0.018565510801640116 0.0029661133417729891 -0.022117383702262849 -0.0026864478474319339 0.0051840096378282926 -0.0035236557978748982 0.0098521993077113242 0.011242036836657648 0.020039752971645029 -0.00079243343694860842 -0.0041645277333826457 -0.0064254632143021153 0.0010689950519911691</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/perbrev_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.23386951165099579 0.010427743189653636 -0.0028960502825791852 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/perlong_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.46015004402632154 0.012098005425288941 -0.0023063661563860645 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/piri_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.15167338081148948 0.028865708666630952 -0.0039380470310594069 -0.0029748418876984258 0 0 0.025591615434500302 0 -0.015925891765161543 0 0 -0.0092184953087304372 0 0.0073696812624435802 0 0 0 0 0 0 0 0.010254315764858279 -0.031719170682793126 0 0 0 0.021453279421545693 0.013916684460702145 0 0 0 0 0 0 0 0 0.0019078632220888912 -0.0087403314220371488 0 0 -0.015514535512079715 0 -0.00084786573086653152 0 0 0 0 0.0088029155332001001 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/psoas_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.25168494641160133 -0.0019799293109292863 -0.0036900628810059579 0.0011351383680702415 0.0011542595873717746 0.00025625277357755206 -0.0033544443551361738 -0.002670774186080381 6.2955756058284985e-05 0.0015567148449767156 0.00016277388490611036 0.0018208701159990641 -0.0049144274578817558 -0.0066723000527263302 0.0014263180724951878 0.0042888254659386787 0.0078374795324085613 -0.0068057319106797579 -0.002326329240522338 0.0079141461486631082 -0.0022846910976982663 -0.027064657020722756 0.00442158871862654 0.00057986815864048539 -0.0018541008769155259 -0.0025843254478621928 -0.014830459542898435 -0.0029262939700814296 0.006884784855737955 -0.00026991069986748075 0.0024849575018911574 -0.020217620199067237 0.014324700201118496 0.015667995576967658 -0.026411561024537469 0.013396440457850059 0.001848064144647677 -0.00039474790943718353 -0.0043955402276925713 -0.0017536917309479074 0.0015097538518803329 0.013774913684821703 -0.0040030922945381011 -0.021184051896537704 0.024141731987555551 -0.022617568132446607 -0.0041193411250420777 -0.0044007207243360888 0.0016072339458533935 0.022270562905117509 -0.010266750719580556 0.026042978575354533 -0.0046939993337007362 0.0023068940788620569 -0.01954352865334533 0.0042048753304650107</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/recfem_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r /jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.51558667179275608 0.049014795233200445 0 -0.0030175986040717065 0 0 0.0018718964948301114 0 0 0 0 0.0026700117169648216 0 0 0 0 0 0 0 0 0 0.015355132854347132 0 0 0 0 -0.0040958983157514889 0 0 0 0 0 0 0 0 0 -0.019155242133945961 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.038828547556047678 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.018300462530110306 0 0 0 0 0 0 0 0 0 -0.018324578178530802 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.00532122240487478 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/sart_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r /jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.60187905975463141 -0.014410663446175686 -0.013162236427059749 0.0022086043032204521 0 0 0.0040552013514624473 0 0 0 0 -0.0013965038638124247 0 0 0 0 0 0 0 0 0 0.017433595336171434 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.030144536564820169 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.034169483753765773 0 0 0 0 0.0067945277075678748 0 0 0 0 0 0 0 0 0 0.0054372193910767136 0 0 0 0 0 0 0 0 0 0.01484282215729491 0 0 0 0 0 0 0 0 0 -0.0298105465523581 0 0 0 0 0 0 0 0 0 0.0049136941400815641 0 0 0 0 0 0.012764920784307689 0 0 0 0.004243445230741401 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/semimem_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r /jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.40441231020809126 -0.036646366321737581 -0.0053295553372656118 0 0 0.00052214645490550565 0 0 0 0 0 0.0035222258586952828 0 0 0 0 0 0 0 0 0 -0.016851203787229072 0 0 0 0 -0.0039238683890677837 0 0 0 0 0 0 0 0 0 0.02106612625155754 0 0 0 0 0 0 0 0 0 0.0033912073112769194 0 0 0 0 0 0 0 0 0 0.049720258034373459 0 0 0 0 -0.0022491256624374363 0 0 0 0 0 0 0 0 0 0 0 0 0 0.0062557707474898581 0 0 0 0 0 -0.029281503882729636 0 0 0 0 0 0 0 0 0 0.02015061241405958 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.010402711130535074 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/semiten_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r /jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.45425035381406559 -0.044494933843667935 -0.0077900108664150031 0 0 0.00068335527888197716 0 0 0 0 0 0.0045298068670010985 0 0 0 0 0 0 0 0 0 -0.028159767506339011 0 0 0 0 -0.0062827713618193257 0 0 0 0 0 0 0 0 0 0.028407974138762428 0 0 0 0 0 0 0 0 0 0.0060236448098991563 0 0 0 0 0 0 0 0 0 0.056375620526155037 -0.0017593587346390552 0 0 0 -0.0028126089303208224 0 0 0 0 0 0 0 0 0 0 0 0 0 0.0080025775268281283 0 0 0 0 0 -0.035112946086313518 0 0 0 0 0 0 0 0 0 0.027918859353440413 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.013080832909465588 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/soleus_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.3846967376231244 0.049708019261063212 -0.011969261279564861 -0.0063856334577774556 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/tfl_r">
				<coordinate_paths>/jointset/hip_r/hip_flexion_r /jointset/hip_r/hip_adduction_r /jointset/hip_r/hip_rotation_r /jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.54672576856437183 0.015727818854308229 0.0014997308473557918 0 -0.0010225629286287172 0 -0.0043185802324261519 0 0 0 0 0.011266851697076634 0 0 0 0 0 0 0 0 0 0.058743572785826322 0 0 0 0 -0.013130996021620297 0 0 0 -0.018861097663333843 0 0 0 0 0 -0.024058241239458218 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.035715505227613298 0 0 0 0 -0.03275646407142118 0 0 0 0.00897002287416865 0 0 0.010470167886881907 0 0 -0.0026174596834491657 0 0 0 0.015647112207923211 0 0 0.0039605396481277918 0 0 0.0061525815134841873 0 0 -0.011135269408398237 0 0 0 0 0 0 -0.024028096005678734 0 0 0 0 0 0 0 0 0 -0.0069247983574648583 0 0 0 0 0 0.014078187692230688 0 0 -0.014413822888311138 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/tibant_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.36151486652801318 -0.048272615770823521 -0.0062211745951507615 0.0050583759812339721 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/tibpost_r">
				<coordinate_paths>/jointset/ankle_r/ankle_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.3807471636308209 0.012347370547947262 -0.0071945672762227355 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/vasint_r">
				<coordinate_paths>/jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.28635696641023328 0.04546110711256196 0 -0.0033180522636193396 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/vaslat_r">
				<coordinate_paths>/jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.30056330086004213 0.039940635282546065 0.01804372251574058 -0.021403577845343157 0.0053628959588571772 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/vasmed_r">
				<coordinate_paths>/jointset/walker_knee_r/knee_angle_r</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.27530705370893954 0.044128421516765493 0 -0.0035600357530160276 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addbrev_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.1424579553345737 -0.0048202350114961694 -0.0043270318449503079 0 0 0 -0.057864002740803167 -0.0028881981296748124 0 0 0 -0.0085237155172700023 0 0 0 0.0063610980330086851 0 0 0 0 0 -0.035068226389368809 0 0 0 0 -0.020602147665675336 0 0 0 0 0 0 0 0 0 0 0.0041512639989732631 0 0 0 0 0 0 0 0 0.0091821001178817897 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addlong_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.2399972012113944 -0.0050096322839078607 0 0 0 0 -0.062840209464707211 0 0 0 0 -0.003190754368873405 0 0 0 0.011610316579460822 0 0 0 0 0 -0.054396626762354287 0 0 0 0 -0.015727648836667916 0 0 0 0.022311634308223239 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.011024239001094602 0 0 0 0 -0.0041663565401486745 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addmagDist_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.21175383797666894 0 -0.001985146484045333 0 0 0 -0.053747416314227928 0 0 0 0 0.024322337974413761 0 0 0 0.014472910134125419 0 0 0 0 0 0.027310111707871402 0.0036671600179983754 0 0 0 0.0081204385800913645 0 0 0 -0.014954554743945636 0 0 -0.0077871602627598594 0 0 0.030406186292750069 0 0 0 0.0065905746728950991 0 0 0 0 0 -0.0090626046551745137 0 0 0 0 -0.012131201538380999 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addmagIsch_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.32342497932085429 -0.0051722988133861211 0.0022619184469413775 0 0 0 -0.037784024487026772 0 0 0 0 0.032873590754376535 0 0 0 0.0092520007908529107 0 0 0 0 0 0.046043391967996519 -0.004577819604663946 0 0 0 0 0 0 0 -0.030500267138343588 0 0 0 0 0 0.028793756473963886 0 0 0 0 0 0 0 0 0 -0.01195498125798904 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addmagMid_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.13863022416877374 0 -0.0041196280379320466 0 0 0 -0.070490374066455946 0 0 0 0 0.0052389201430273731 0 0 0 0.01409573223549347 0 0 0 0 0 -0.0050067826816050818 0.0071283130212371759 0 0 0 -0.0032880938109580387 0 0 0 0 0 0 0 0 0 0.028249660374009115 0 0 0 0.017564365061451669 0 0 0 0 -0.0046460566661973403 0 0 0 0 0 0 -0.0037891959785965345 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/addmagProx_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.12156858711261964 0.0051590890534458974 -0.0074589288984416328 0 0 0 -0.052723847408208409 -0.0029639917796365797 0 0 0 -0.0096321440789043315 -0.0040605261649240406 0 0 0.0030759352036192895 0 0 0 0 0 -0.025009588599022203 0.00549972764027668 0 0 0 -0.016447567799397649 0 0 0 0 0 0 0 0 0 0.0060174224944241385 0.0045966283428936728 0 0 0 0 0 0 0 0.01170403976090398 0.0055772263223452384 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/bflh_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l /jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.41464944674238952 -0.033804193833689419 0.0042515646249915648 -0.0047921447731998365 0 0.0007099115400475744 0.0072269478203416991 0.0012530504055560331 0 0 0 0.0020802787647012278 0 0 0 0 0 0 0 0 0 -0.026945916235790991 0 0 0 0 -0.003802705164509132 0 0 0 0 0 0 0 0 0 0.022206171068366313 0 0 0 0 0 0 0 0 0 0.0049726456481512865 0 0 0 0 0 0 0 0 0 0.055922277350264477 0 0 0 0 0.0038310256498585728 0 0 0 0 0 0 0 0 0 0.0093652769384993482 0 0 0 0.0058966033688021176 0 0 0 0 0 -0.033149758384959392 0 0 0 0 0 0 0 0 0 0.022968591611926114 0 0 0 -0.0039262982098191863 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.011941818330752181 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/bfsh_l">
				<coordinate_paths>/jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.230311179915965 -0.023103272751798864 0 -0.0021341757184107687 0 0.00021800521333063171</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/edl_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.51246508991314477 -0.039263537506980591 -0.0046695585308409535 0 0 0.0039806524328725099</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/ehl_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.47549375831791613 -0.042615538863815208 -0.0056428020478767335 0.0029250363099891439 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/fdl_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.5008458525902959 0.011312291511319435 -0.0076225577340659377 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/fhl_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.47701282571388975 0.017937721768541748 -0.008044273556912505 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/gaslat_l">
				<coordinate_paths>/jointset/walker_knee_l/knee_angle_l /jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.52952169243017322 0.053661869548592055 -0.0096649853027466134 -0.0080498115552431956 0.0018227554462523989 1.9728708486290941e-05 -0.027694585533741514 -0.00044992205939951727 0.00062859589973256278 0.00099463466922721324 -0.00056353428713760349 0.013262584662219227 -0.00065496208639507201 -0.00020947009121457871 -0.0005523805650132996 -0.014244371721529758 0.0013139520395417307 3.1302021162179613e-05 0.005285841241078647 -0.00044981407354270409 -0.00061349218077960763</coefficients>
						<dimension>2</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/gasmed_l">
				<coordinate_paths>/jointset/walker_knee_l/knee_angle_l /jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.53657083039971432 0.053210571837640608 -0.007468629600203067 -0.0074644004632648522 0 0 -0.012595357726881288 0 0 0 0 -0.0078319102878644329 0 0 0 0 0 0 0.00065717390973708324 0 0</coefficients>
						<dimension>2</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmax1_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.20811096501774121 0.023118269328265981 0.017230207907770915 -0.0072959122441290745 -0.0024683495638340024 0.0095732375195342091 0.019631733731885623 0.020790392450889442 -0.012853585040500694 0.0019510507826787551 -0.0016135126957775045 -0.008502867145955547 0.0010538530029705622 8.1229643813180981e-05 -0.0023995781404540298 -0.00023599311892625178 0.0057956170224741296 0.0024307669788463868 -0.002226762864526458 0.0040611666493680304 -0.0024087008830419063 0.051730900573085471 -0.031869631277766139 -0.0051040225281293759 0.017505497949989013 -0.0027779062909528978 0.019303358458036331 0.028206002400164031 -0.00085022343348311333 -0.00069165516143961602 -0.0037933540838137611 0.0028255342227242308 -0.018597205166202623 -0.00010185669871906876 -0.0012816126884754658 0.0044829627428646717 -0.0027452586714107573 0.0077814196643081444 -0.00095602959934787911 -0.012866678680553072 -0.0065093167545136974 -0.0063611109091984315 -0.0096032270410727327 0.0081518177957295105 0.0090505635868914705 -0.0020170878114400249 -0.00092056072249484331 0.0037361451185857772 -0.0071643161591186128 0.0046448589406208763 0.0063800558649579073 -0.0092416719971797848 0.0055133865001097161 -0.0063983334928175255 -0.0054871111591231125 -0.0040361527048704045</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmax2_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.23286903659000704 0.024075020952968495 0.02284482000243784 -0.012340765934678401 -0.0027934892120483551 0.0039318548609281901 0.0083862147007706424 0.0028119571112380534 0.0043581533207284117 0.0017285030464712476 -0.0056265772521154941 -0.0023427642286174433 -0.010175206270457092 -0.0059026103126757212 0.0206914432816213 0.0052762627068524675 0.0089273593352161545 -0.028494221543608578 -0.0024128771796985762 0.020102706330348163 -0.0048410990954348065 0.066250552203669225 -0.023497973310820132 -0.012101705327100948 0.0080473968711137697 0.0080849671074651724 0.02065841655356929 0.033760991858651154 -0.003076575695972009 -0.021414123687535914 -0.017868972399905758 -0.010756860290884027 0.017128196801981271 0.0097237384421181138 -0.014100746546130184 0.0034217586774553917 -0.0069448101194781757 0.0034780557864611513 -0.0012832909000782245 -0.0069018720326384751 -0.0092018562006125071 -0.01621151442355652 0.012258572101702092 0.02037872301660134 0.0062986334585479293 -0.010680854328976053 -0.0027040436591016584 0.00068348464014149888 -0.0010100739233898815 0.0085991242258086666 0.0084163311832446703 -0.015446913931772367 0.0041977698850699215 -0.0015557825984990178 -0.00550399182902306 -0.0026730981444221466</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmax3_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.2303640164622329 0.02118983098009606 0.0086219336570926806 -0.0053900813479322253 0 0 -0.050816309040891468 -0.0068175991250244827 0.008923838883766657 0 0 0.017842721186894388 -0.013013074502539261 0.0030378990371339562 0 0.017479094679771739 0 0 0 0 0 0.082739045042175427 -0.011249454602889373 0 0 0 0.05558765243799605 0.01594320591341156 -0.013713338546035314 0 -0.040049594119749225 0.020815083679389824 0 -0.044689763821212085 0 0 0.0073785912682051554 0 0 0.0078991034022481161 -0.038705861996087575 0 0 0 0 0.037032923834136935 -0.018547977221328713 0 0 0.012160314934961816 0 0.0080293457739188528 0.0067681750693231015 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmed1_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.13920823220868392 -0.0078283852173291046 0.0081158551201800638 0 0 0 0.057707116010323967 0.015100149130173867 -0.0270737819583283 0 0 -0.0088306501842698171 0 0 0 -0.006017221704342832 0 0 0 0 0 0.011112218806619976 -0.050676901910435591 -0.011552448322998787 0 0 -0.0088742373113934268 0.015185358157812122 0.019310140751282678 0 0.0075771438855028739 0 0 0 0 0 -0.0084259786164471336 0 0 0.020313987507742545 -0.019549600403852275 -0.013904866965741461 0 0 0 0 0 0.0068412118728693062 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmed2_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.16971277281535718 0.010649017027819003 0.0018812948739682701 0 0 0 0.052569341196038337 0.016974886790713281 -0.026954947273896992 0 0 -0.009650996189927848 -0.0043098854459940484 0 0 -0.0053315649530639077 0 0 0 0 0 0.021525816114913113 -0.052356364397396299 0 0 0 0.00492486287479645 0.015284913066908847 0 0 0 0 0 0 0 0 -0.0037985818896963666 0 0 0 -0.02426038863283635 -0.011804932743562611 0.023021982652578234 0 0 0 0 0.0076940173637068694 -0.023282425857002752 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmed3_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.13229991818225317 0.023515518714048344 0 0 0 0 0.043476616542461197 0.018644009945852108 -0.02514965235112725 0 0 -0.010982141411579167 -0.0064779029081028687 0.0067846980850518176 0 -0.0036228560396210116 0 0 0 0 0 0.026931528774873738 -0.047990050505107788 0 0 0 0.011501415373961274 0.018849919872237223 0 0 0 0 0 0 0 0 0 0 0 0 -0.022602017573140686 -0.01195797469063218 0.01921948789615412 0 0 0 0 0.0062535464008044049 -0.022200582841968786 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmin1_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.10723714842638903 -0.01452392612993835 0.01177008407817595 0.0047699499818054545 0 0 0.05468489075343496 0.0034397562402425142 -0.02713822270714978 -0.0072868105117819132 0 -0.0061969938731537893 -0.0036497152543282793 0 0 -0.0061658078071224372 0 0 0 0 0 -0.0085409247153319587 -0.047402871062585422 0 0 0 -0.011618362933670504 0.022072685611925484 0 0 0.006205016865807632 0 0 0 0 0 -0.0045091776471706414 0 -0.013750203384112522 0.01401197608618618 -0.023520819702241944 0 0.036403967247670581 0.010855792747021873 0 0 0 0 0 0 -0.016448111152319849 0 0 0.0080863569947290815 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmin2_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.1130213579572879 0.0036573322801312915 0.0061090578911457069 0 0 0 0.050302504128443074 -0.0046016563534472758 -0.024325806130697038 0 0 -0.0075714592379329745 0 0 0 -0.0049761505599328956 0 0 0 0 0 -0.0030764670150812416 -0.047941852352090711 0 0.0094970566910494922 0 0.0036731668598085792 0.017225638153078603 0 0 0 0 0 0 0 0 -0.0041951431575317109 0 0 0 -0.020476575529498092 0 0 0.0068938152357806365 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/glmin3_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.09101490202025915 0.014645380032357448 0 0 0 0 0.042076914016831522 -0.002567951007306675 -0.020804898961688592 0 0 -0.0091429769830163009 0.0027427475311752507 0.0086080119535563628 0 -0.0031122641828027842 0 0 0 0 0 0.003371037217782538 -0.041029700647827426 0 0 0 0.012606818650655664 0.016959850827398391 0 0 0 -0.012077142344914594 0 0 0 0 0 -0.0060958607228371719 0 0 -0.01984012949031707 0 0 0 0 0 0 0.0075450711098009448 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/grac_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l /jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.43600195562867167 -0.026504001676177173 -0.0098006220102160313 0 0 0.00036303844008189621 0.0054123389838565406 0.0029246322717451706 0 0 0 0.0027327351106844534 0 0 0 0 0 0 0 0 0 -0.059856721354884852 0 0 0 0 -0.0051010638274388963 0 0 0 0 0 0 0 0 0 0.030391438140385051 0 0 0 -0.004453674629361499 0 0 0 0 0 0.014174258555337656 0 0 0 0 0 0 0 0 0 -0.015081303978920503 -0.0029971237330029352 0 0 0 -0.0052362480184205296 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.031524863322485198 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.0088632439496318365 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/iliacus_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.22728401455203567 -0.01060671291982297 2.4191901472028064e-05 0.0012001170700051828 0.00011077350956560082 0.0007687185809468291 0.006446844758608938 -0.00070933993695175503 -3.0882757080381669e-05 -0.00042092272514757898 0.00015875836982918773 -0.00015242693471037696 -0.003667218526268582 0.0020980050845815154 0.00071365746962743506 0.0047716087970068226 -0.0017524488080617028 0.0012777837119287466 -0.00046138814509826687 -0.0026051886644709709 -0.0043014125773426694 -0.038887271585532672 -0.00040838953859400403 -0.0029176952963760614 0.00054160485525012647 6.7746186901946771e-05 -0.016883682793087992 0.00049834984939359553 0.0016030713055245826 0.00037418219134569919 0.003463892484792749 0.0082271101511689464 -0.00053154883708661396 0.011558634784374805 0.0021928014462070534 0.01414507698769636 -0.00049832842608649598 -0.002247606562211828 0.0010659242427000059 -0.001457073956676363 0.0023621065635935604 -0.0076539097205249023 -0.00031576260203305197 -0.0078664744727701894 -0.0097125587700788874 -0.020611210488097918 -0.0032363578015850662 0.0061761354040401045 0.0001117492740075173 0.0037389557677223735 0.0077480782038149565 0.013405504467715379 0.0040859050014488722 -0.0041433028178292581 -0.0021593578099237285 -0.0030176081654646647</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/perbrev_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.23386829399904999 0.010401055742942438 -0.0028672641106492636 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/perlong_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.46014815852179503 0.012058298362357967 -0.0022627517573889696 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/piri_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.15157206650676786 0.02847053461287348 -0.0031695750180786662 -0.0029006931942520573 0 0 0.025592235087569141 0.002114518581172827 -0.013690655905258881 0 0 -0.0081599865531912525 0 0 0 0 0 0 0 0 0 0.010904516140252743 -0.029161150767257421 0 0 0 0.021080170055753186 0.010584886273438485 0 0 -0.0035306029961512482 0 0 0 0 0 0.0014445182740215755 -0.0062373482691457181 0 0 -0.01522870968445221 0 -0.0059236274303260793 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/psoas_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.25189714465743468 -0.0019740501452415837 -0.0033281138176946196 0.00054091048220665907 -0.00017380268308726088 5.7927011516326951e-05 -0.0034149537787235926 -0.0019708068757714309 0.00025870319712488921 0.0026998471471284514 -0.0011495109088742596 -7.1602836221400728e-05 -0.0041170782998434961 -0.0056010272216759603 0.0037518078735362744 0.0035046545373262944 0.00076335642159050228 -0.0047047748665933042 0.0030702954677797934 0.00071636717625530764 0.0019781520063521601 -0.027162435338056814 0.0048271875119411441 -0.00066332584903794627 -0.0028921362065989775 0.00038355880966135016 -0.012384360339413021 -0.0028974865000947867 0.011236305972577063 -0.0053396676335096122 0.0037005129948838454 -0.014032313951555082 0.017513305212709412 0.0027644306764700796 -0.01130130637666711 -0.00048810163024624669 0.00092957142594074515 -0.00082333090455258989 -0.0089265519023199891 0.0029264488858790883 0.00089890672699902694 0.019175029465751985 -0.015790069880730506 -0.0074858492407088124 0.023352674527342212 -0.0056494714401409156 -0.0033403296534736133 -0.010560249502192035 0.0091461764485671841 0.013715413729054991 -0.022888838026887612 0.013593244858423146 -0.0033889519361559972 0.0090003811201506186 -0.012407541656337564 0.0027715013192796865</coefficients>
						<dimension>3</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/recfem_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l /jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.51564501088418746 0.049173555185483796 0 -0.003156564313017756 0 0 0.0017908722456538876 0 0 0 0 0.0025716869422223675 0 0 0 0 0 0 0 0 0 0.015392936813903088 0 0 0 0 -0.0037705894953765739 0 0 0 0 0 0 0 0 0 -0.019570622202644467 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.038679000264125317 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.018551726467764849 0 0 0 0 0 0 0 0 0 -0.018175315109873674 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.0051083347869386557 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/sart_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l /jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.60187334127533243 -0.014501102659225391 -0.012845622949489202 0.0020280904147735855 0 0 0.0040441418816151925 0 0 0 0 -0.001805039764270041 0 0 0 0 0 0 0 0 0 0.017432663556068605 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.029719641956029483 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.034438798884152813 0 0 0 0 0.0065764048559541471 0 0 0 0 0 0 0 0 0 0.0053741191400849282 0 0 0 0 0 0 0 0 0 0.019370559569170151 0 0 0 0 0 0 0 0 0 -0.029173242327875524 0 0 0 0 0 0 0 0 0 0.0048552815352901095 0 0 0 0 0 0 0 0 0 0.0045160100614073263 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/semimem_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l /jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.40426157791554551 -0.036505359325030268 -0.0053348931961217172 0 0 0.00049840527360163966 -0.0011169589059575238 0 0 0 0 0.0033805830773855133 0 0 0 0 0 0 0 0 0 -0.016877732896272792 0 0 0 0 -0.0029405735070635788 0 0 0 0 0 0 0 0 0 0.021034369692553068 0 0 0 0 0 0 0 0 0 0.0032002843839623141 0 0 0 0 0 0 0 0 0 0.049629460927009657 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.029675470208912997 0 0 0 0 0 0 0 0 0 0.020516722833035891 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.010459577450647257 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/semiten_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l /jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.45419252106098584 -0.044329497217511511 -0.0079454531881154727 0 0 0.00066483147243026619 0 0.00077147232017033939 0 0 0 0.0037006435736307314 0.002150773970589524 0 0 0 0 0 0 0 0 -0.028139964131124955 0 0 0 0 -0.0069553199883362346 0 0 0 0 0 0 0 0 0 0.028406441516085509 0 0 0 0 0 0 0 0 0 0.0059292092776198398 0 0 0 0 0 0 0 0 0 0.056051471979700396 -0.0013096461167544037 0 0 0 -0.0026920394313834917 0 0 0 0 0 0 0 0 0 0 0 0 0 0.0087654869405602975 0 0 0 0 0 -0.035792842732527828 0 0 0 0 0 0 0 0 0 0.028523298001440954 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.013114205763229723 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/soleus_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.38468924471692501 0.049706751014425371 -0.01188347593288493 -0.0064149429174478736 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/tfl_l">
				<coordinate_paths>/jointset/hip_l/hip_flexion_l /jointset/hip_l/hip_adduction_l /jointset/hip_l/hip_rotation_l /jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.5467180619557156 0.016545359994180803 0 0 -0.00061673389644893576 0 -0.0044009386811298739 0 0 0 0 0.011951828845994239 0 0 0 0 0 0 0 0 0 0.058588228409462345 0 0 0 0 -0.013307949897632286 0 0 0 -0.018103373722831172 0 0 0 0 0 -0.024238809175242713 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.035809158921243665 0 0 0 0 -0.033487840924423695 0 0 0 0.0079822108299752916 0 0 0.010186216712683037 0 0 0 0 0 0 0.016056336235603073 0 0 0 0 0 0.0062496878156633965 0 0 0 0 0 -0.0090724758135829926 0 0 0 -0.023772889588639816 0 0 0 0 0 0 0 0 0 -0.0098277210778680932 0 0 0 0 0 0.015193633614400591 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0</coefficients>
						<dimension>4</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/tibant_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.36150351069578829 -0.048294310721204735 -0.0060957586985189932 0.0051072885497510665 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/tibpost_l">
				<coordinate_paths>/jointset/ankle_l/ankle_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.38074629202945898 0.012330039906748892 -0.0071749492993243742 0 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/vasint_l">
				<coordinate_paths>/jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.28636799914859812 0.04526309760887709 0 -0.0031699613699046085 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/vaslat_l">
				<coordinate_paths>/jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.30058080937622922 0.040101647729258567 0.016759666822506191 -0.019574243859785047 0.0046780969856371288 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
			<FunctionBasedPath name="/forceset/vasmed_l">
				<coordinate_paths>/jointset/walker_knee_l/knee_angle_l</coordinate_paths>
				<length_function>
					<MultivariatePolynomialFunction>
						<coefficients>0.27533093157243765 0.04383600335239192 0 -0.0033385086884260818 0 0</coefficients>
						<dimension>1</dimension>
						<order>5</order>
					</MultivariatePolynomialFunction>
				</length_function>
			</FunctionBasedPath>
		</objects>
		<groups />
	</Set_FunctionBasedPath_>
</OpenSimDocument>
